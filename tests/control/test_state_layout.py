"""Where each quantity sits in the adaptive law's flat vectors
(impedance.control.adaptive.layout), and that the three readers of the layout
agree: the named views (AdaptiveState.view / flat), the compiled kernel's
output (kernel.law_kernel) and adaptive_law's named output.

The reference is the documented order, indexed by hand (tests/adaptive_cases.py):
state ``e_m, de_m, ∫ϖ, ∫ϖ deᵀ, ∫ϖ eᵀ`` (m x m blocks row-major); output
``u_0, e, de, ϖ, Â, B̂, ĉ``, then the state derivative.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.kernel import compile_kernels, law_kernel, law_rows
from impedance.control.adaptive.law import adaptive_law
from impedance.control.adaptive.layout import (
    output_layout,
    output_offsets,
    state_layout,
    state_offsets,
)
from impedance.control.adaptive.state import AdaptiveState
from impedance.errors import InvalidInputError
from tests.support.adaptive_cases import (
    assert_close,
    law_by_loops,
    paper_like_1d,
    random_gains,
    random_reference,
    random_state,
)

MS = [1, 2, 3]


@pytest.fixture(autouse=True, scope="module")
def _one_version():
    """The kernels' one compiled version (what the package calls), not one for
    these tests' arrays."""
    compile_kernels()


def _gains(rng, m):
    return random_gains(rng, m) if m > 1 else paper_like_1d()


@pytest.mark.parametrize("m", MS)
def test_state_blocks(m):
    offsets = state_layout(m)
    assert offsets == tuple(int(v) for v in state_offsets(m))
    assert offsets[0] == 0
    assert np.diff(offsets).tolist() == [m, m, m, m * m, m * m]
    assert offsets[-1] == AdaptiveState.size(m) == 3 * m + 2 * m * m
    assert state_layout(m) is offsets  # cached


@pytest.mark.parametrize("m", MS)
def test_output_blocks(m):
    offsets = output_layout(m)
    assert offsets == tuple(int(v) for v in output_offsets(m))
    assert offsets[0] == 0
    sizes = np.diff(offsets).tolist()
    assert sizes == [m, m, m, m, m * m, m * m, m, 3 * m + 2 * m * m]
    assert output_layout(m) is offsets  # cached


@pytest.mark.parametrize("m", MS)
def test_state_view_flat_round_trip(rng, m):
    size = AdaptiveState.size(m)
    assert size == 3 * m + 2 * m * m
    for lead in [(), (5,), (2, 3)]:
        x = rng.normal(size=(*lead, size))
        s = AdaptiveState.view(x, m)
        assert s.int_varpi_de.shape == (*lead, m, m)
        for field in s:
            assert np.shares_memory(field, x)  # views, not copies
        np.testing.assert_array_equal(s.flat(), x)
    # the layout: e_m, de_m, int varpi, then the two m x m integrals row-major
    x = np.arange(size, dtype=float)
    s = AdaptiveState.view(x, m)
    np.testing.assert_array_equal(s.e_m, np.arange(m))
    np.testing.assert_array_equal(s.de_m, np.arange(m, 2 * m))
    np.testing.assert_array_equal(s.int_varpi, np.arange(2 * m, 3 * m))
    for j in range(m):
        for k in range(m):
            assert s.int_varpi_de[j, k] == 3 * m + j * m + k
            assert s.int_varpi_e[j, k] == 3 * m + m * m + j * m + k


@pytest.mark.parametrize("m", MS)
def test_view_offsets_are_the_layouts(m):
    """Each named view starts where state_layout says its block starts."""
    x = np.arange(AdaptiveState.size(m), dtype=float)
    starts = [int(np.ravel(field)[0]) for field in AdaptiveState.view(x, m)]
    assert starts == list(state_layout(m)[:-1])


@pytest.mark.parametrize("m", MS)
def test_kernel_output_blocks_against_the_hand_layout(rng, m):
    """The kernel writes every entry of its output (a NaN-filled buffer comes back
    finite: the blocks tile it), each block where output_layout says, with the
    values of the loops; adaptive_law's named fields are those blocks."""
    gains = _gains(rng, m)
    mats, c_hat0 = gains.law_parameters
    r = rng.uniform(-0.5, 0.5, m)
    dr = rng.uniform(-1.0, 1.0, m)
    ref = random_reference(rng, r)
    state = random_state(rng, m)
    out = np.full(output_layout(m)[-1], np.nan)
    law_kernel(mats, c_hat0, ref.p, ref.v, ref.a, r, dr, state, out)
    assert np.all(np.isfinite(out))
    expected = law_by_loops(gains, ref, r, dr, state)
    u0, e, de, w, A, B, c, dx, end = output_layout(m)
    blocks = {
        "u0": out[u0:e],
        "e": out[e:de],
        "de": out[de:w],
        "varpi": out[w:A],
        "A_hat": out[A:B].reshape(m, m),
        "B_hat": out[B:c].reshape(m, m),
        "c_hat": out[c:dx],
        "dstate": out[dx:end],
    }
    named = adaptive_law(gains, ref, r, dr, state)
    for name, block in blocks.items():
        assert_close(block, expected[name], name)
        np.testing.assert_array_equal(getattr(named, name), block, err_msg=name)
    # The derivative, through the state's named views, block by block.
    d = AdaptiveState.view(out[dx:end], m)
    assert_close(d.e_m, expected["d_e_m"], "d e_m")
    assert_close(d.de_m, expected["d_de_m"], "d de_m")
    assert_close(d.int_varpi, expected["d_int_varpi"], "d int varpi")
    assert_close(d.int_varpi_de, expected["d_int_varpi_de"], "d int varpi de")
    assert_close(d.int_varpi_e, expected["d_int_varpi_e"], "d int varpi e")


@pytest.mark.parametrize("m", MS)
def test_kernel_reads_the_state_where_the_views_write_it(rng, m):
    """A state built from named blocks (AdaptiveState(...).flat()) is read by the
    kernel block by block: only ∫ϖ set moves c_hat by -Q_c ∫ϖ and nothing else of
    A_hat, B_hat; only ∫ϖ deᵀ moves A_hat by Q_a ∫ϖ deᵀ; only ∫ϖ eᵀ moves B_hat."""
    gains = _gains(rng, m)
    r = np.zeros(m)
    ref = random_reference(rng, r)
    zeros, square = np.zeros(m), np.zeros((m, m))
    # e_m = e and de_m = de: xi = dxi = 0, so varpi = 0 and only the integrals act.
    e, de = ref.p - r, ref.v
    base = adaptive_law(gains, ref, r, zeros, AdaptiveState(e, de, zeros, square, square).flat())
    np.testing.assert_allclose(base.varpi, 0.0, atol=1e-15)
    iv = rng.normal(size=m)
    ivde, ive = rng.normal(size=(m, m)), rng.normal(size=(m, m))
    cases = {
        "int_varpi": (AdaptiveState(e, de, iv, square, square), "c_hat", -gains.Q_c @ iv),
        "int_varpi_de": (AdaptiveState(e, de, zeros, ivde, square), "A_hat", gains.Q_a @ ivde),
        "int_varpi_e": (AdaptiveState(e, de, zeros, square, ive), "B_hat", gains.Q_b @ ive),
    }
    for label, (state, moved, shift) in cases.items():
        out = adaptive_law(gains, ref, r, zeros, state.flat())
        for name in ("c_hat", "A_hat", "B_hat"):
            want = getattr(base, name) + (shift if name == moved else 0.0)
            assert_close(getattr(out, name), want, f"{label}: {name}")


def test_law_rows_is_law_kernel_row_by_row(rng):
    m = 2
    gains = random_gains(rng, m)
    mats, c_hat0 = gains.law_parameters
    r = rng.uniform(-0.5, 0.5, (4, m))
    dr = rng.uniform(-1.0, 1.0, (4, m))
    ref = random_reference(rng, r)
    states = random_state(rng, m, (4,))
    rows = np.empty((4, output_layout(m)[-1]))
    law_rows(mats, c_hat0, ref.p, ref.v, ref.a, r, dr, states, rows)
    for k in range(4):
        one = np.empty(output_layout(m)[-1])
        law_kernel(mats, c_hat0, ref.p[k], ref.v[k], ref.a[k], r[k], dr[k], states[k], one)
        np.testing.assert_array_equal(rows[k], one)


def test_kernel_refuses_a_wrong_output_length(rng, paper_gains):
    mats, c_hat0 = paper_gains.law_parameters
    z = np.zeros(2)
    with pytest.raises(ValueError, match="wrong input lengths"):
        law_kernel(mats, c_hat0, z, z, z, z, z, np.zeros(14), np.empty(output_layout(2)[-1] - 1))


@pytest.mark.parametrize("size", [13, 15])
def test_view_refuses_a_state_of_the_wrong_length(size):
    with pytest.raises(InvalidInputError, match="14"):
        AdaptiveState.view(np.zeros(size), 2)
