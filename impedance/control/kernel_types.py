"""The array types of the compiled kernels' signatures: one compiled version each.

numba compiles a kernel anew for every combination of its arguments' layouts
and read-only flags it meets, unless it is given its signatures. The law's
callers pass contiguous arrays and read-only views (a reference block, a
broadcast, the slice of a state), so without signatures the adaptive law's
kernel was compiled three times and the square torque map twice, 5 s of a
fresh install's first run (about 13 s of compiling for one paper run, cut to
the 7.6 s of one version each). Declared here, each kernel has one version
that takes any layout (``"A"``: numba converts a contiguous array to it) and
inputs declared read-only (a writable array converts to that too), compiled
once and cached (``cache=True``); the arithmetic, and so every result, is the
same.

The version is compiled (or loaded from numba's cache) on demand, by
:func:`compile_for` when a kernel's module is first used (a controller's
construction), not when the package is imported: a process that never runs a
law, and every test worker while it collects, compiles nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba import types
from numba.core.dispatcher import Dispatcher

__all__ = ["IN1", "IN2", "IN3", "OUT1", "OUT2", "compile_for", "compiler"]

IN1 = types.Array(types.float64, 1, "A", readonly=True)
"""A read-only float vector of any layout."""
IN2 = types.Array(types.float64, 2, "A", readonly=True)
"""A read-only float matrix of any layout."""
IN3 = types.Array(types.float64, 3, "A", readonly=True)
"""A read-only stack of float matrices of any layout."""
OUT1 = types.Array(types.float64, 1, "A")
"""A writable float vector (a kernel's output) of any layout."""
OUT2 = types.Array(types.float64, 2, "A")
"""A writable float matrix (a kernel's output) of any layout."""


def compile_for(kernel: Any, signature: Any) -> None:
    """Compile the lazy ``numba.njit`` dispatcher ``kernel`` for ``signature``
    (or load it from numba's cache) and allow it no other version: what
    ``numba.njit(signature)`` does at import, done when called. Nothing under
    ``NUMBA_DISABLE_JIT=1`` (``kernel`` is then the Python function)."""
    if isinstance(kernel, Dispatcher):
        kernel.compile(signature)
        kernel.disable_compile()


def compiler(*kernels: tuple[Any, Any]) -> Callable[[], None]:
    """A function that compiles each ``(kernel, signature)`` with :func:`compile_for`,
    in order (a kernel another calls first), once a process: its later calls
    are a flag's test (the hot path calls it before the kernels)."""
    done = False

    def compile_kernels() -> None:
        nonlocal done
        if not done:
            for kernel, signature in kernels:
                compile_for(kernel, signature)
            done = True

    return compile_kernels
