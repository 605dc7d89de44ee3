"""Whether the PyBullet GUI can open a window here, asked before any work: PyBullet itself ends
the process (exit status 1) when its X display cannot be opened."""

from __future__ import annotations

import ctypes
import os
import sys

from ..errors import InputError


def display_problem() -> str | None:
    """Why a GUI window cannot be opened here, or None if it can. On Linux PyBullet draws through
    X11 (XWayland under Wayland): ``DISPLAY`` must name a display that accepts a connection."""
    if not sys.platform.startswith("linux"):
        return None
    display = os.environ.get("DISPLAY")
    if not display:
        return "DISPLAY is not set"
    try:
        x11 = ctypes.CDLL("libX11.so.6")
    except OSError:
        return "libX11 is not installed"
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        return f"cannot open display '{display}'"
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x11.XCloseDisplay(handle)
    return None


def require_display(key: str = "--gui") -> None:
    """A one-line :class:`InputError` naming ``key`` unless a GUI window can be opened."""
    problem = display_problem()
    if problem:
        raise InputError(f"no display to show the GUI on ({problem}): run without {key}", key=key)
