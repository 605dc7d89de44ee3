"""The propagation engines by name: what gives a source's received-power field in a building.

``image`` is the project's image-method model (:func:`~.model.model_for`); ``sionna`` a map traced
by Sionna RT (:func:`~.sionna.traced_field`, an optional extra, imported only when chosen). Both
give an object with ``power_dbm(xy, z)``, ``parts`` and ``calibration``, which the sensors, the
surveys and the RSS map read alike.
"""

from __future__ import annotations

from ..errors import InputError
from .model import model_for

DEFAULT_ENGINE = "image"


def _image(plan, source, cfg, engine_cfg, progress):
    return model_for(plan, source, cfg)


def _sionna(plan, source, cfg, engine_cfg, progress):
    from .sionna import traced_field

    return traced_field(plan, source, cfg, engine_cfg, progress)


ENGINES = {"image": _image, "sionna": _sionna}


def check_engine(name: str, key: str = "--radio-engine") -> str:
    if name not in ENGINES:
        raise InputError(f"unknown radio engine '{name}'; expected one of {', '.join(ENGINES)}", key=key)
    return name


def radio_field(plan, source, cfg, engine: str = DEFAULT_ENGINE, engine_cfg=None, progress: bool = True):
    """The field of ``source`` in ``plan`` from ``engine`` with the radio settings ``cfg`` and the
    engine's own settings ``engine_cfg`` (the sionna engine's ``SionnaConfig``; None: defaults)."""
    return ENGINES[check_engine(engine)](plan, source, cfg, engine_cfg, progress)
