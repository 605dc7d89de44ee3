"""The shipped worlds, as the data package ``ffs_bullet.worlds`` (YAML files; scenario sets in ``scenarios/``)."""
