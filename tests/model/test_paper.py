"""The constants of the paper's Section 5 (impedance.model.paper): gravity, the
task frame and the desired and constraint trajectories, with the readings of
docs/paper-reading.md."""

from __future__ import annotations

import numpy as np

from impedance.model.paper import (
    PAPER_FRAME,
    PAPER_GRAVITY,
    paper_constraint,
    paper_desired,
    paper_desired_as_printed,
)

EPS = np.finfo(float).eps


def test_gravity_and_frame(paper_arm):
    assert PAPER_GRAVITY == (0.0, -9.81, 0.0)
    assert PAPER_FRAME == "tip"
    # The paper's arm is loaded with them.
    np.testing.assert_array_equal(paper_arm.gravity, PAPER_GRAVITY)
    assert paper_arm.frame == PAPER_FRAME


T_SECTION5 = np.linspace(0.0, 20.0, 20001)


def test_paper_desired_on_its_line():
    """x_d - y_d + 0.35 = 0 at all t; the terms are O(0.35), so rounding ~1e-16."""
    point = paper_desired().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.35
    np.testing.assert_allclose(residual, 0.0, atol=4 * EPS)
    # the velocity and acceleration keep it on the line
    np.testing.assert_allclose(point.v[:, 0] - point.v[:, 1], 0.0, atol=4 * EPS)
    np.testing.assert_allclose(point.a[:, 0] - point.a[:, 1], 0.0, atol=4 * EPS)
    # and the formulas are the adopted reading: x_d = -0.1 cos 2t, y_d = 0.35 - 0.1 cos 2t
    c = np.cos(2.0 * T_SECTION5)
    np.testing.assert_allclose(point.p, np.c_[-0.1 * c, 0.35 - 0.1 * c], atol=4 * EPS)


def test_paper_constraint_on_its_line():
    point = paper_constraint().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.25
    np.testing.assert_allclose(residual, 0.0, atol=4 * EPS)
    c = np.cos(2.0 * T_SECTION5)
    np.testing.assert_allclose(point.p, np.c_[0.05 - 0.1 * c, 0.3 - 0.1 * c], atol=4 * EPS)


def test_constraint_is_the_projection_of_the_desired_point():
    """r_e - r_d = (0.05, -0.05) at all t: along the line's normal (1, -1)/sqrt 2,
    length 0.05 sqrt 2 = 0.0707 m, so r_e is the orthogonal projection of r_d."""
    r_d = paper_desired().evaluate(T_SECTION5).p
    r_e = paper_constraint().evaluate(T_SECTION5).p
    np.testing.assert_allclose(r_e - r_d, np.broadcast_to([0.05, -0.05], r_d.shape), atol=4 * EPS)
    # the offset is orthogonal to the line direction (1, 1)
    np.testing.assert_allclose((r_e - r_d) @ [1.0, 1.0], 0.0, atol=4 * EPS)
    np.testing.assert_allclose(np.linalg.norm(r_e - r_d, axis=1), 0.05 * np.sqrt(2.0), rtol=1e-14)


def test_as_printed_desired_is_off_its_line():
    """x_d = +0.1 cos 2t: x_d - y_d + 0.35 = 0.2 cos 2t, zero only where cos 2t = 0."""
    point = paper_desired_as_printed().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.35
    np.testing.assert_allclose(residual, 0.2 * np.cos(2.0 * T_SECTION5), atol=4 * EPS)
    assert np.max(np.abs(residual)) > 0.19
    np.testing.assert_allclose(point.p[:, 1], paper_desired().evaluate(T_SECTION5).p[:, 1])
