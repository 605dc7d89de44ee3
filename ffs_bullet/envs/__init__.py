"""A Gymnasium environment over the trial loop, for learned searchers (optional extra ``gym``).

``import ffs_bullet.envs`` registers ``ffs_bullet/RadioSearch-v0``; then
``gymnasium.make("ffs_bullet/RadioSearch-v0", world="steinman6", source="B")`` makes a
:class:`RadioSearchEnv`, and :func:`controller_policy` lets any registered controller act as its
policy. The package metadata also names :func:`register_envs` under Gymnasium's
``gymnasium.envs`` entry-point group, for the Gymnasium versions that load plugins from it.
"""

from __future__ import annotations

try:
    import gymnasium
except ModuleNotFoundError as exc:  # pragma: no cover - depends on the installed extras
    raise ModuleNotFoundError("ffs_bullet.envs needs Gymnasium: pip install 'ffs-bullet[gym]'",
                              name=exc.name) from None

from .policy import ControllerPolicy, controller_policy
from .radio_search import RadioSearchEnv

ENV_ID = "ffs_bullet/RadioSearch-v0"
ENTRY_POINT = "ffs_bullet.envs.radio_search:RadioSearchEnv"

__all__ = ["ENV_ID", "ControllerPolicy", "RadioSearchEnv", "controller_policy", "register_envs"]


def register_envs() -> None:
    """Register the environment with Gymnasium (once; a second call changes nothing)."""
    if ENV_ID not in gymnasium.envs.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)


register_envs()
