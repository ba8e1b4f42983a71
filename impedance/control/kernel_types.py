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
"""

from __future__ import annotations

from numba import types

__all__ = ["IN1", "IN2", "IN3", "OUT1", "OUT2"]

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
