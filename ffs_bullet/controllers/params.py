"""Controller parameters: frozen dataclasses whose fields declare their unit, range and scale.

A parameter field is declared with :func:`param`; its metadata gives the valid range, whether
it is tuned on a log or linear scale, and a one-line help text with the unit. The same
declaration validates parameter files (``--params FILE``), ``--param name=value`` overrides and
tuning search spaces, so a name or value is checked the same way everywhere.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from ..config import check_number, did_you_mean, load_yaml
from ..errors import InputError


def param(default: Any, low: float | None = None, high: float | None = None, *, scale: str = "linear",
          help: str = "", tunable: bool = True, integer: bool = False, choices: tuple | None = None):
    """A parameter field: ``default`` within ``[low, high]``, tuned on ``scale`` ('linear'|'log')."""
    meta = {"low": low, "high": high, "scale": scale, "help": help, "tunable": tunable and choices is None,
            "integer": integer, "choices": choices}
    return dataclasses.field(default=default, metadata=meta)


def spec(cls) -> dict[str, dict]:
    """Name -> metadata (with ``default``) of every parameter of a params dataclass."""
    return {f.name: {**f.metadata, "default": f.default} for f in dataclasses.fields(cls)}


def rows(cls) -> list[dict]:
    """One row per parameter of a params dataclass, in declaration order: name, default, low,
    high, choices and help (None, or an empty help, where a field declares none)."""
    out = []
    for f in dataclasses.fields(cls):
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = None
        m = f.metadata
        choices = m.get("choices")
        out.append({"name": f.name, "default": default, "low": m.get("low"), "high": m.get("high"),
                    "choices": list(choices) if choices is not None else None, "help": m.get("help", "")})
    return out


def with_defaults(cls, name: str, defaults: Mapping[str, Any]):
    """A frozen params dataclass ``name`` with the fields of ``cls`` (ranges, help, order) and
    ``defaults`` for some of them: a named parameter set that validates like ``cls``. Bind it to
    ``name`` in the module of ``cls``, where pickle looks for it."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(defaults) - set(fields))
    if unknown:
        raise ValueError(f"{name}: no parameters {', '.join(unknown)} in {cls.__name__}")
    made = dataclasses.make_dataclass(
        name, [(f.name, f.type, dataclasses.field(default=defaults.get(f.name, f.default), metadata=f.metadata))
               for f in fields.values()], frozen=True)
    made.__module__ = cls.__module__
    validate(made())
    made.__doc__ = f"{cls.__name__} with other defaults: " + ", ".join(f"{k} = {v}" for k, v in defaults.items())
    return made


def validate(params) -> None:
    """Check every field of a params instance against its declared range; raise InputError."""
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        m = f.metadata
        if m.get("choices") is not None:
            if value not in m["choices"]:
                raise InputError(f"expected one of {', '.join(map(str, m['choices']))}, got {value!r}", key=f.name)
        elif isinstance(f.default, bool):
            if not isinstance(value, bool):
                raise InputError(f"expected true or false, got {value!r}", key=f.name)
        else:
            check_number(value, None, f.name, low=m.get("low"), high=m.get("high"), integer=m.get("integer", False))


def coerce(cls, name: str, value: Any, source: str | None = None):
    """``value`` converted to the type of parameter ``name`` of ``cls`` (strings from the CLI)."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    if name not in fields:
        raise InputError(f"unknown parameter{did_you_mean(name, fields)}; expected one of {', '.join(fields)}",
                         source=source, key=name)
    f = fields[name]
    if isinstance(value, str):
        text = value.strip()
        if isinstance(f.default, bool):
            if text.lower() not in ("true", "false", "1", "0", "yes", "no", "on", "off"):
                raise InputError(f"expected true or false, got '{value}'", source=source, key=name)
            return text.lower() in ("true", "1", "yes", "on")
        if isinstance(f.default, (int, float)):
            try:
                value = float(text)
            except ValueError:
                raise InputError(f"expected a number, got '{value}'", source=source, key=name) from None
    if isinstance(f.default, bool) or f.metadata.get("choices") is not None:
        return value
    if isinstance(f.default, int) and isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(f.default, float) and isinstance(value, int) and not isinstance(value, bool) \
            and value.bit_length() <= 1000:  # larger integers are left for validate() to refuse
        return float(value)
    return value


def build(cls, overrides: Mapping[str, Any] | None = None, source: str | None = None):
    """A validated ``cls`` instance from defaults plus ``overrides`` (name -> value)."""
    values = {name: coerce(cls, str(name), v, source) for name, v in (overrides or {}).items()}
    try:
        obj = cls(**values)
        validate(obj)
    except InputError as exc:
        raise InputError(str(exc).split(": ", 1)[-1] if exc.key else str(exc), source=source, key=exc.key) from None
    return obj


def parse_overrides(items: list[str] | None, controller: str | None = None) -> dict[str, str]:
    """``["tau_G=0.2", "ffs.zeta_B=50"]`` (from ``--param``) -> ``{"tau_G": "0.2", "zeta_B": "50"}``:
    a ``CONTROLLER.`` prefix must name ``controller`` (parameter names have no dots)."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        target, dot, bare = name.strip().rpartition(".")
        if not sep or not bare:
            raise InputError(f"expected [CONTROLLER.]NAME=VALUE, got '{item}'", key="--param")
        if dot and target != controller:
            raise InputError(f"'{target}' is not the controller here ({controller}), in '{item}'", key="--param")
        out[bare] = value
    return out


def load_params_file(path: str, controller: str) -> dict[str, Any]:
    """Read a parameter file: a mapping of names to values, optionally nested under the
    controller's name (``ffs: {tau_G: 0.2}``), as written by ``ffs-bullet tune``."""
    data = load_yaml(path)
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise InputError("expected a mapping of parameter names to values", source=str(path))
    if controller in data and isinstance(data[controller], Mapping):
        data = data[controller]
    elif "controller" in data and "params" in data:
        if data["controller"] != controller:
            raise InputError(f"parameters are for controller '{data['controller']}', not '{controller}'",
                             source=str(path), key="controller")
        data = data["params"]
        if not isinstance(data, Mapping):
            raise InputError("expected a mapping of parameter names to values", source=str(path), key="params")
    for k, v in data.items():
        if isinstance(v, (Mapping, list)) or (isinstance(v, float) and not math.isfinite(v)):
            raise InputError("expected a single finite value", source=str(path), key=str(k))
    return {str(k): v for k, v in data.items()}
