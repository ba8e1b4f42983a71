"""What does the work in the adaptive law: the ablation tables of docs/baselines.md.

Runs every named bundled scenario (default: all of them; every one has a
contact) with the three controllers and the two ablations of the adaptive law
(``adaptive-frozen``: Â, B̂, ĉ held at their initial values; ``adaptive-c-only``:
only ĉ adapts), through :func:`impedance.studies.comparison.compare`, and
prints one Markdown table per scenario: the metrics of ``impedance compare``
(window: the scenario's metrics window) and how far each estimate moved over
the run (max over entries of max - min), then one line saying which part of
the law makes the adaptive law's difference against its frozen self::

    PYTHONPATH=. .venv/bin/python benchmarks/ablation.py [SCENARIO ...] [--set KEY=VALUE ...]
        [--design Q11,Q22]

``--set`` changes a scenario key for every run (a number); ``--design`` sets
``P_1, P_2`` from :func:`~impedance.control.adaptive.lyapunov.design_from_Q`
(eq. 11) for a diagonal Lyapunov ``Q``.

The numbers are deterministic (a re-run on another machine differs at the
integrator's tolerance, docs/testing.md), so the tables can be redone and
compared.
"""

from __future__ import annotations

import argparse
import sys
import time
import tomllib

import numpy as np

from impedance.control.adaptive import design_from_Q
from impedance.resources import bundled_scenarios
from impedance.scenario import load_scenario
from impedance.studies.comparison import compare

KINDS = ("adaptive", "adaptive-c-only", "adaptive-frozen", "classical", "force-tracking")
ESTIMATES = ("A_hat", "B_hat", "c_hat")
NEGLIGIBLE = 1e-6
"""[m]: a change of the rms position error below 1 µm is reported as negligible."""


def _moved(result, name: str) -> float:
    """max over entries of (max - min) over the run of diagnostic ``name``; nan if not recorded."""
    try:
        values = np.asarray(result.diagnostics[name])
    except KeyError:
        return float("nan")
    return float(np.ptp(values.reshape(len(values), -1), axis=0).max())


def _cell(value: float, scale: float = 1.0, digits: str = ".3g") -> str:
    return "n/a" if not np.isfinite(value) else format(value * scale, digits)


def table(name: str, overrides: dict[str, object]) -> str:
    """The Markdown table and verdict of one scenario."""
    scenario = load_scenario(name)
    if overrides:
        scenario = scenario.with_overrides(overrides)
    start = time.perf_counter()
    comparison = compare(scenario, KINDS, formats=())
    wall = time.perf_counter() - start
    window = next(iter(comparison.metrics.values())).window
    changed = "".join(f", `{k} = {v:.4g}`" for k, v in overrides.items())
    lines = [
        f"#### `{name}`{changed} (window {window[0]:g}-{window[1]:g} s)",
        "",
        "| controller | ‖e‖ rms [mm] | ‖e‖ max [mm] | normal-force err max [N] | "
        "‖f_d - f‖ max [N] | ΔÂ [1/s] | ΔB̂ [1/s²] | Δĉ [m/s²] | ĉ final [m/s²] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    rms = {}
    for kind in KINDS:
        m, result = comparison.metrics[kind], comparison.results[kind]
        rms[kind] = m.position_error_rms_window
        moved = [_moved(result, e) for e in ESTIMATES]
        try:
            c_final = np.asarray(result.diagnostics["c_hat"])[-1]
            final = "(" + ", ".join(f"{v:.3g}" for v in c_final) + ")"
        except KeyError:
            final = "n/a"
        flag = "" if m.complete else f" (stopped: {m.message[:40]})"
        lines.append(
            f"| {kind}{flag} | {_cell(m.position_error_rms_window, 1e3)} | "
            f"{_cell(m.position_error_max_window, 1e3)} | "
            f"{_cell(m.normal_force_error_max_window)} | "
            f"{_cell(m.force_error_norm_max_window)} | "
            + " | ".join(_cell(v, digits=".2g") for v in moved)
            + f" | {final} |"
        )
    full, c_only, frozen = rms["adaptive"], rms["adaptive-c-only"], rms["adaptive-frozen"]
    gap = frozen - full
    lines.append("")
    if abs(gap) <= max(0.01 * full, NEGLIGIBLE):
        verdict = f"adaptation changes the rms error by {abs(gap) * 1e3:.2g} mm only"
    else:
        share = round(100 * (frozen - c_only) / gap)
        verdict = (
            f"frozen - adaptive = {gap * 1e3:.3g} mm rms; ĉ alone gives {share} % "
            f"of it, Â and B̂ the remaining {100 - share} % "
            f"(c-only - adaptive = {(c_only - full) * 1e3:.2g} mm)"
        )
    best = min(("classical", "force-tracking"), key=lambda k: rms[k])
    lines.append(f"Ablation: {verdict}. Best baseline: {best}, {rms[best] * 1e3:.3g} mm rms.")
    print(f"{name}: {wall:.0f} s for the five runs", file=sys.stderr)
    return "\n".join(lines)


def designed(text: str, names: list[str], overrides: dict[str, object]) -> dict[str, float]:
    """``gains.P_1``, ``gains.P_2`` of :func:`design_from_Q` for ``Q = diag(Q11, Q22)``
    per axis, with the (scalar, common) ``A_m``, ``B_m`` of the first scenario."""
    q11, q22 = (float(v) for v in text.split(","))
    gains = load_scenario(names[0]).with_overrides(overrides)["gains"]
    design = design_from_Q(float(gains["A_m"]), float(gains["B_m"]), [q11, q22], dim=1)
    return {"gains.P_1": float(design.P[0, 1]), "gains.P_2": float(design.P[1, 1])}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", help="bundled scenario names (default: all)")
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help="a TOML value"
    )
    parser.add_argument(
        "--design",
        metavar="Q11,Q22",
        help="P_1, P_2 from design_from_Q(A_m, B_m, diag(Q11 I, Q22 I)) (eq. 11), "
        "A_m and B_m the scenario's scalars; the paper's Q is 1000,259.9",
    )
    args = parser.parse_args(argv)
    overrides: dict[str, object] = {}
    for item in args.set:
        key, _, value = item.partition("=")
        overrides[key.strip()] = tomllib.loads(f"v = {value}")["v"]
    if args.design:
        overrides.update(designed(args.design, args.scenarios or ["paper"], overrides))
    names = args.scenarios or list(bundled_scenarios())
    for name in names:
        print(table(name, overrides), end="\n\n", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
