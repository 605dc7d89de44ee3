"""Controllers by name: ``make_controller("ffs", params)``. Imports are lazy, so a name costs
nothing until it is used.

Three ways to name a controller:

- a built-in name (:data:`CONTROLLERS`);
- an import path ``package.module:ClassName`` of a :class:`~ffs_bullet.controllers.Controller`
  subclass (the module must be importable: installed, or on ``PYTHONPATH``);
- a name that an installed package registers in the entry-point group :data:`ENTRY_POINTS`
  (``[project.entry-points."ffs_bullet.controllers"] mine = "mypkg.search:Mine"``).

docs/controllers.md describes what a controller receives and returns.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import importlib.util
import inspect
import re
import sys
from importlib.metadata import entry_points
from pathlib import Path

from ..config import did_you_mean
from ..errors import InputError
from .params import build

#: Name -> "module:Class" below this package.
CONTROLLERS = {
    "ffs": "ffs.controller:FFSController",
    "ffs-paper": "ffs.controller:FFSPaperController",
    "gacrw": "gacrw:GACRWController",
    "tgs": "tgs:TGSController",
    "chemotaxis": "chemotaxis:ChemotaxisController",
    "ga": "ga:GradientAscentController",
    "oracle": "oracle:OracleController",
    "bayes": "bayes.controller:BayesController",
    "bayes-map": "bayes.reference:BayesMapController",
    "bayes-model": "bayes.reference:BayesModelController",
}
#: The entry-point group in which installed packages register controllers by name.
ENTRY_POINTS = "ffs_bullet.controllers"


def controller_names() -> list[str]:
    """The built-in controllers, then those installed packages register (entry points)."""
    builtin = [name for name in CONTROLLERS if _spec_exists(name)]
    return builtin + sorted(set(_registered()) - set(builtin))


def _spec_exists(name: str) -> bool:
    module = CONTROLLERS[name].split(":")[0]
    try:
        return importlib.util.find_spec(f"{__package__}.{module}") is not None
    except ModuleNotFoundError:
        return False


def _registered() -> dict:
    return {ep.name: ep for ep in entry_points(group=ENTRY_POINTS)}


def controller_class(name: str):
    """The controller class that ``name`` names (built-in, ``module:Class`` or entry point);
    a one-line InputError saying why if there is none."""
    if name in CONTROLLERS and _spec_exists(name):
        module, cls = CONTROLLERS[name].split(":")
        return getattr(importlib.import_module(f".{module}", __package__), cls)
    if ":" in name:
        return _checked(_import(name), name)
    registered = _registered()
    if name in registered:
        try:
            cls = registered[name].load()
        except Exception as exc:  # noqa: BLE001 - any failure of a plugin's import is the user's to see
            raise InputError(f"entry point '{name}' ({registered[name].value}) does not load "
                             f"({type(exc).__name__}: {exc})", key="--controller") from None
        return _checked(cls, name)
    names = controller_names()
    raise InputError(f"unknown controller '{name}'{did_you_mean(name, names)}; available: {', '.join(names)}, or "
                     "package.module:ClassName", key="--controller")


def _import(path: str):
    module_name, _, attr = path.partition(":")
    if not module_name or not attr or ":" in attr:
        raise InputError(f"expected package.module:ClassName, got '{path}'", key="--controller")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # noqa: BLE001 - a user's module may fail in any way on import
        raise InputError(f"cannot import '{module_name}' ({type(exc).__name__}: {exc}); is it installed or on "
                         "PYTHONPATH?", key="--controller") from None
    try:
        obj = module
        for part in attr.split("."):
            obj = getattr(obj, part)
    except AttributeError:
        raise InputError(f"module '{module_name}' has no '{attr}'", key="--controller") from None
    return obj


def _checked(cls, name: str):
    """``cls`` if it is a usable controller class, else an InputError naming what it lacks."""
    from .base import Controller

    if not (inspect.isclass(cls) and issubclass(cls, Controller)):
        raise InputError(f"'{name}' is not a controller: expected a subclass of ffs_bullet.controllers.Controller, "
                         f"got {cls!r}", key="--controller")
    if inspect.isabstract(cls):
        missing = ", ".join(sorted(cls.__abstractmethods__))
        raise InputError(f"'{name}' is not a controller: it does not implement {missing}", key="--controller")
    if not (isinstance(getattr(cls, "Params", None), type) and dataclasses.is_dataclass(cls.Params)):
        raise InputError(f"'{name}' is not a controller: expected a Params dataclass of its parameters (an empty "
                         "one if it has none)", key="--controller")
    return cls


def summary(cls) -> str:
    """One line on what controller class ``cls`` does: the first sentence of its own docstring,
    else of its module's (a sentence ends at a full stop before a capital; Sphinx roles reduced to
    their text); empty if neither has one."""
    text = cls.__dict__.get("__doc__") or getattr(inspect.getmodule(cls), "__doc__", None) or ""
    paragraph = " ".join(text.strip().split("\n\n")[0].split())
    paragraph = re.sub(r":[a-z]+:`~?([^`]+)`", r"\1", paragraph).replace("``", "")
    return re.split(r"(?<=\.)\s+(?=[A-Z])", paragraph, maxsplit=1)[0]


def catalog() -> list[dict]:
    """Every controller :func:`controller_names` lists: name, privileged, summary. An installed
    plugin that does not load is listed with ``privileged`` None and the reason as its summary."""
    out = []
    for name in controller_names():
        try:
            cls = controller_class(name)
        except InputError as exc:
            out.append({"name": name, "privileged": None, "summary": exc.message})
            continue
        out.append({"name": name, "privileged": bool(cls.privileged), "summary": summary(cls)})
    return out


def controller_identity(name: str, overrides: dict | None = None) -> dict:
    """What a batch records of controller ``name``'s code and parameters: a built-in's registry
    name and the package version; for a plugged-in one (import path or entry point) its class and
    the sha256 of its module's source file; both with every parameter's value (defaults plus
    ``overrides``)."""
    from .. import __version__

    cls = controller_class(name)
    if name in CONTROLLERS and _spec_exists(name):
        code = {"builtin": name, "version": __version__}
    else:
        module = sys.modules[cls.__module__]
        try:
            path = inspect.getsourcefile(module) or module.__file__
            digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
        except (TypeError, OSError):  # a module without a file (built in, or made at run time)
            digest = None
        code = {"class": f"{cls.__module__}:{cls.__qualname__}", "sha256": digest}
    params = build(cls.Params, overrides)
    return {**code, "params": {f.name: getattr(params, f.name) for f in dataclasses.fields(params)}}


def make_controller(name: str, overrides: dict | None = None, source: str | None = None):
    """A fresh controller ``name`` with its defaults plus validated ``overrides``."""
    cls = controller_class(name)
    return cls(build(cls.Params, overrides, source))
