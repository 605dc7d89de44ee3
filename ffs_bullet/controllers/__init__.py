"""Search controllers (no physics): FFS, GACRW, TGS, chemotaxis, plain GA and the oracle."""

from .base import Controller, TaskInfo
from .registry import controller_class, controller_identity, controller_names, make_controller

__all__ = ["Controller", "TaskInfo", "controller_class", "controller_identity", "controller_names", "make_controller"]
