"""Controllers by name: ``make_controller("ffs", params)``. Imports are lazy, so a name costs
nothing until it is used."""

from __future__ import annotations

import importlib
import importlib.util

from ..config import did_you_mean
from ..errors import InputError
from .params import build

#: Name -> "module:Class" below this package.
CONTROLLERS = {
    "ffs": "ffs.controller:FFSController",
    "gacrw": "gacrw:GACRWController",
    "tgs": "tgs:TGSController",
    "chemotaxis": "chemotaxis:ChemotaxisController",
    "ga": "ga:GradientAscentController",
    "oracle": "oracle:OracleController",
    "bayes": "bayes.controller:BayesController",
}


def controller_names() -> list[str]:
    return [name for name in CONTROLLERS if _spec_exists(name)]


def _spec_exists(name: str) -> bool:
    module = CONTROLLERS[name].split(":")[0]
    try:
        return importlib.util.find_spec(f"{__package__}.{module}") is not None
    except ModuleNotFoundError:
        return False


def controller_class(name: str):
    """The controller class registered as ``name``; InputError with a hint if unknown."""
    if name not in CONTROLLERS or not _spec_exists(name):
        names = controller_names()
        raise InputError(f"unknown controller '{name}'{did_you_mean(name, names)}; available: {', '.join(names)}",
                         key="--controller")
    module, cls = CONTROLLERS[name].split(":")
    return getattr(importlib.import_module(f".{module}", __package__), cls)


def make_controller(name: str, overrides: dict | None = None, source: str | None = None):
    """A fresh controller ``name`` with its defaults plus validated ``overrides``."""
    cls = controller_class(name)
    return cls(build(cls.Params, overrides, source))
