"""Strict reading of YAML-like mappings into typed values, with errors that name file and key.

Every loader in the project (worlds, parameter files, scenario sets, fault specs) reads its
documents through a :class:`Reader`, so unknown keys, wrong types and out-of-range values are
reported the same way everywhere: ``<file>: <key>: expected …`` plus a "did you mean" hint.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError

def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """A ``" (did you mean 'x'?)"`` hint for ``name``, or an empty string. Case is compared last:
    a name that differs from a choice only in case (``tau_c``, ``tau_C``) gets that choice, and
    other near misses are matched ignoring case."""
    choices = [str(c) for c in choices]
    by_case = {c.lower(): c for c in reversed(choices)}
    text = str(name)
    close = [by_case[text.lower()]] if text.lower() in by_case else \
        [by_case[c] for c in difflib.get_close_matches(text.lower(), list(by_case), n=1, cutoff=0.6)]
    return f" (did you mean '{close[0]}'?)" if close and close[0] != text else ""


class _StrictLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader (libyaml's where PyYAML was built with it: the same documents, several
    times faster) that refuses a mapping with the same key twice instead of keeping the last."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=deep)
                try:
                    first = seen.get(key)
                except TypeError:  # an unhashable key: the base class says so
                    continue
                if first is not None:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key '{key}' (first on line {first})", key_node.start_mark)
                seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep=deep)


#: The loader of every YAML document the project reads: safe, and strict about duplicate keys.
SAFE_LOADER = _StrictLoader


def parse_yaml(text: str) -> Any:
    """Parse YAML text with the safe loader (no arbitrary objects; a key twice in one mapping is
    a :class:`yaml.YAMLError`)."""
    return yaml.load(text, Loader=SAFE_LOADER)


def load_yaml(path: str | Path) -> Any:
    """Parse a YAML file, turning I/O and syntax errors into one-line :class:`InputError`."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("file not found", source=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read file ({exc.__class__.__name__})", source=str(path)) from None
    try:
        return parse_yaml(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise InputError(f"{where}{problem}", source=str(path)) from None
    except RecursionError:
        raise InputError("YAML nested too deeply", source=str(path)) from None


class Reader:
    """Typed access to one mapping of a document, for error messages that name file and key."""

    def __init__(self, data: Any, source: str, key: str = ""):
        self.source = source
        self.key = key
        if not isinstance(data, Mapping):
            self.fail(f"expected a mapping, got {describe(data)}")
        self.data = data

    def child_key(self, name: str | int) -> str:
        if isinstance(name, int):
            return f"{self.key}[{name}]"
        return f"{self.key}.{name}" if self.key else str(name)

    def fail(self, message: str, key: str | None = None) -> None:
        raise InputError(message, source=self.source, key=self.key if key is None else key)

    def reject_unknown(self, allowed: Iterable[str]) -> None:
        allowed = list(allowed)
        for name in self.data:
            if not isinstance(name, str) or name not in allowed:
                hint = did_you_mean(str(name), allowed)
                self.fail(f"unknown key{hint}; expected one of {', '.join(allowed)}", self.child_key(str(name)))

    def has(self, name: str) -> bool:
        return name in self.data and self.data[name] is not None

    def raw(self, name: str, default: Any = ..., *, required: bool = False) -> Any:
        if name not in self.data or self.data[name] is None:
            if required or default is ...:
                self.fail("missing required key", self.child_key(name))
            return default
        return self.data[name]

    def sub(self, name: str) -> Reader:
        return Reader(self.raw(name, required=True), self.source, self.child_key(name))

    def string(self, name: str, default: Any = ..., *, choices: Iterable[str] | None = None) -> str:
        value = self.raw(name, default)
        if value is default and default is not ...:
            return value
        if not isinstance(value, str) or not value.strip():
            self.fail(f"expected a non-empty string, got {describe(value)}", self.child_key(name))
        if choices is not None:
            choices = list(choices)
            if value not in choices:
                self.fail(f"unknown value '{value}'{did_you_mean(value, choices)}; expected one of "
                          f"{', '.join(choices)}", self.child_key(name))
        return value

    def number(self, name: str, default: Any = ..., *, low: float | None = None, high: float | None = None,
               low_open: bool = False, integer: bool = False) -> float:
        value = self.raw(name, default)
        if value is default and default is not ...:
            return value
        return check_number(value, self.source, self.child_key(name), low=low, high=high,
                            low_open=low_open, integer=integer)

    def boolean(self, name: str, default: Any = ...) -> bool:
        value = self.raw(name, default)
        if not isinstance(value, bool):
            self.fail(f"expected true or false, got {describe(value)}", self.child_key(name))
        return value

    def sequence(self, name: str, default: Any = ..., *, min_len: int = 0) -> list:
        value = self.raw(name, default)
        if value is default and default is not ...:
            return value
        if not isinstance(value, (list, tuple)):
            self.fail(f"expected a list, got {describe(value)}", self.child_key(name))
        if len(value) < min_len:
            self.fail(f"expected at least {min_len} entr{'y' if min_len == 1 else 'ies'}, got {len(value)}",
                      self.child_key(name))
        return list(value)

    def point(self, name: str, default: Any = ...) -> tuple[float, float]:
        value = self.raw(name, default)
        if value is default and default is not ...:
            return value
        return check_point(value, self.source, self.child_key(name))


def describe(value: Any) -> str:
    """A short description of a value's type for error messages."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"a boolean ({value})"
    if isinstance(value, (int, float)):
        return f"the number {value}"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "..."
        return f"the string '{shown}'"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    return f"a {type(value).__name__}"


def check_number(value: Any, source: str | None, key: str, *, low: float | None = None,
                 high: float | None = None, low_open: bool = False, integer: bool = False) -> float:
    """Validate one finite number (optionally an integer) within ``[low, high]``."""
    kind = "an integer" if integer else "a number"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"expected {kind}, got {describe(value)}", source=source, key=key)
    if isinstance(value, int) and value.bit_length() > 1000:  # beyond what a float holds
        raise InputError(f"expected a finite number, got an integer of {value.bit_length()} bits", source=source,
                         key=key)
    if not math.isfinite(value):
        raise InputError(f"expected a finite number, got {value}", source=source, key=key)
    if integer and value != int(value):
        raise InputError(f"expected an integer, got {value}", source=source, key=key)
    if low is not None and (value <= low if low_open else value < low):
        raise InputError(f"expected a value {'>' if low_open else '>='} {low:g}, got {value:g}",
                         source=source, key=key)
    if high is not None and value > high:
        raise InputError(f"expected a value <= {high:g}, got {value:g}", source=source, key=key)
    return int(value) if integer else float(value)


def check_point(value: Any, source: str | None, key: str) -> tuple[float, float]:
    """Validate a 2D point ``[x, y]`` of finite numbers (metres)."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InputError(f"expected a pair of numbers [x, y], got {describe(value)}", source=source, key=key)
    x = check_number(value[0], source, f"{key}[0]")
    y = check_number(value[1], source, f"{key}[1]")
    return (x, y)


def check_limits(settings: Any, limits: Mapping[str, tuple]) -> None:
    """Check each field of the dataclass ``settings`` against ``limits``, field -> (type, low,
    high): a bool, a str among the choices ``low``, or a number in [low, high] (whole for int);
    an :class:`InputError` naming the field otherwise."""
    for f in dataclasses.fields(settings):
        value = getattr(settings, f.name)
        kind, low, high = limits[f.name]
        if kind is bool:
            if not isinstance(value, bool):
                raise InputError(f"expected true or false, got {value!r}", key=f.name)
        elif kind is str:
            if value not in low:
                raise InputError(f"expected one of {', '.join(low)}, got {value!r}", key=f.name)
        else:
            check_number(value, None, f.name, low=low, high=high, integer=kind is int)


def from_limits(cls, mapping: Any, source: str, limits: Mapping[str, tuple]):
    """A ``cls`` (a dataclass checked by :func:`check_limits`) from a YAML mapping: unknown keys
    are refused, missing ones keep their defaults, each value is read as its limits say."""
    if mapping is None:
        return cls()
    r = Reader(mapping, source)
    names = [f.name for f in dataclasses.fields(cls)]
    r.reject_unknown(names)
    values = {}
    for name in filter(r.has, names):
        kind, low, high = limits[name]
        if kind is bool:
            values[name] = r.boolean(name)
        elif kind is str:
            values[name] = r.string(name, choices=low)
        else:
            values[name] = r.number(name, low=low, high=high, integer=kind is int)
    return cls(**values)
