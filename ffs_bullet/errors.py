"""The project's one error type for bad input: the CLI prints it as one line and exits 2."""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input: a file, a key, or a value that is not what was expected.

    The message is one line and names the file (when there is one), the key and what was
    expected, e.g. ``worlds/x.yaml: walls[2].to: expected a pair of numbers [x, y]``.
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None):
        parts = [p for p in (source, key) if p]
        text = ": ".join(parts + [message])
        super().__init__(" ".join(text.split()))
        self.message = message
        self.source = source
        self.key = key
