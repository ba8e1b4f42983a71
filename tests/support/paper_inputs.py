"""The paper scenario's file, its URDF and its adaptive gains as a scenario's
``[gains]`` table writes them: the starting point of the bad-input catalogues
(tests/test_bad_input.py, tests/test_bad_input_extremes.py)."""

from __future__ import annotations

from impedance.resources import scenario_dir, urdf_dir

PAPER_TOML = scenario_dir() / "paper.toml"
PAPER_URDF = urdf_dir() / "planar_2link.urdf"
GAINS = {
    "Q_a": 1.5,
    "Q_b": 1.5,
    "Q_c": 1.5,
    "A_m": 20.0,
    "B_m": 400.0,
    "P_1": 1.25,
    "P_2": 6.56,
    "A_hat0": 45.0,
    "B_hat0": 30.0,
    "c_hat0": [1.0, 1.0],
}
"""``sims/paper.toml``'s ``[gains]``, Section 5's values."""
