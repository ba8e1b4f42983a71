"""What native libraries print: :func:`captured_stderr`.

Pinocchio's URDF parser (urdfdom, C++) writes its own error report straight to
the process's standard error, beside the exception it raises. The package
turns the exception into a one-line message; the report would be two stray
lines above it. :func:`captured_stderr` holds that output while a call runs:
on success it is passed on unchanged, on failure it is the caller's to put
into its message (:meth:`NativeOutput.detail`).
"""

from __future__ import annotations

import os
import sys
import tempfile
from types import TracebackType
from typing import IO

__all__ = ["NativeOutput", "captured_stderr"]

MAX_DETAIL = 200
"""At most this many characters of a native report go into a message."""


class NativeOutput:
    """Collects file descriptor 2 during a ``with`` block (:func:`captured_stderr`)."""

    def __init__(self) -> None:
        self.text = ""
        """What was written, after the block."""
        self._saved: int | None = None
        self._file: IO[bytes] | None = None

    def __enter__(self) -> NativeOutput:
        try:
            sys.stderr.flush()
            self._file = held = tempfile.TemporaryFile()  # closed in _restore
            self._saved = os.dup(2)
            os.dup2(held.fileno(), 2)
        except (OSError, ValueError):  # no usable descriptor 2: capture nothing
            self._restore()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._file is not None and self._saved is not None:
            self._file.seek(0)
            self.text = self._file.read().decode("utf-8", errors="replace")
        self._restore()
        if kind is None and self.text:  # nothing went wrong: the output is not ours
            os.write(2, self.text.encode("utf-8", errors="replace"))

    def _restore(self) -> None:
        if self._saved is not None:
            os.dup2(self._saved, 2)
            os.close(self._saved)
            self._saved = None
        if self._file is not None:
            self._file.close()
            self._file = None

    def detail(self) -> str:
        """``" (<first lines of the report>)"``, cut to :data:`MAX_DETAIL`
        characters, or ``""`` when nothing was written."""
        text = " ".join(line.strip() for line in self.text.splitlines() if line.strip())
        if not text:
            return ""
        return f" ({text if len(text) <= MAX_DETAIL else text[: MAX_DETAIL - 3] + '...'})"


def captured_stderr() -> NativeOutput:
    """A context manager holding what native code writes to standard error
    (file descriptor 2) during the block: passed on when the block succeeds,
    kept in ``.text`` (and :meth:`NativeOutput.detail`) when it raises."""
    return NativeOutput()
