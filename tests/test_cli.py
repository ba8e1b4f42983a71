"""The ``impedance`` command line (impedance.cli): every command and flag, the
exit status and the one-line error messages. The numbers behind the commands
are tested with their modules (tests/sim, tests/studies)."""

from __future__ import annotations

import csv
import importlib
import json
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from impedance import cli
from impedance.cli import build_parser, main
from impedance.errors import InvalidInputError, OutputError, SimulationError
from impedance.resources import scenario_dir
from impedance.results.result import SimulationResult
from impedance.scenario import CONTROLLERS, list_scenarios, load_scenario

FIGURES = ("position", "force", "torque", "gains")
PAPER_TOML = scenario_dir() / "paper.toml"
PNG = b"\x89PNG\r\n\x1a\n"


def _paper_toml_text() -> str:
    return PAPER_TOML.read_text(encoding="utf-8")


def _no_temp_files(folder: Path) -> bool:
    return not [p for p in folder.rglob("*") if p.name.startswith(".") or p.suffix == ".tmp"]


def _one_line_error(err: str, command: str) -> None:
    assert err.count("\n") == 1, err
    assert err.startswith(f"impedance {command}: error: "), err
    assert "Traceback" not in err


def test_every_command_is_documented():
    parser = build_parser()
    text = parser.format_help()
    for command in ("list", "run", "paper", "view", "compare", "sweep"):
        assert command in text
    assert cli.__doc__ is not None
    for command in ("list", "run", "paper", "view", "compare", "sweep"):
        assert f"impedance {command}" in cli.__doc__


def test_a_command_is_required(capsys):
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2
    assert "required" in capsys.readouterr().err


# ------------------------------------------------------------ list


def test_cli_list(capsys):
    """Each bundled scenario: its name and one-line description, then its file."""
    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    scenarios = list_scenarios()
    assert len(lines) == 2 * len(scenarios)
    names = [line.split()[0] for line in lines[::2]]
    assert names == sorted(scenarios)
    assert {"paper", "paper_as_printed", "paper_disturbed"} <= set(names)
    for first, second, (name, path) in zip(lines[::2], lines[1::2], scenarios.items(), strict=True):
        assert first.startswith(name)
        assert second.strip() == str(path)
        description = first[len(name) :].strip()
        assert description
        assert description == load_scenario(path).data["description"]
    assert any("Figs. 5-7" in line for line in lines if line.startswith("paper_disturbed"))


# ------------------------------------------------------------ show


@pytest.mark.parametrize("name", sorted(list_scenarios()))
def test_cli_show_prints_a_scenario_that_loads_back_the_same(name, tmp_path, capsys):
    """Every key resolved, defaults filled: the text loads to the same scenario."""
    assert main(["show", name]) == 0
    text = capsys.readouterr().out
    path = tmp_path / "shown.toml"
    path.write_text(text, encoding="utf-8")
    assert load_scenario(path).data == load_scenario(name).data
    assert text.startswith(f"# Scenario {name!r} from ")


def test_cli_show_has_every_key_with_its_unit(capsys):
    from impedance.scenario.schema import SCHEMA, Key

    assert main(["show", "paper", "--set", "simulation.horizon=2.5"]) == 0
    text = capsys.readouterr().out
    assert "\nhorizon = 2.5                   # [s]\n" in text
    # a default the file leaves out is filled in, with its meaning
    assert '\nkind = "none"                   # f_tilde model\n' in text
    for table in ("robot", "desired", "environment.rest", "controller.force_tracking", "gains"):
        assert f"\n[{table}]\n" in text
    for key, spec in SCHEMA["simulation"].items():
        assert isinstance(spec, Key)
        assert f"\n{key} = " in text, key
    # a table the chosen controller does not read says so
    assert "[controller.impedance]\n# not read by the 'adaptive' controller" in text
    assert "# P_0: not set" in text
    # every gain is printed with its unit (docs/paper-reading.md: the units of the gains)
    gains = text.split("\n[gains]\n", 1)[1].split("\n[", 1)[0]
    for line in gains.splitlines():
        assert re.search(r"\[[^\]]+\]", line.split("#", 1)[1]), line


def test_cli_show_writes_a_relative_urdf_path_absolute(tmp_path, capsys):
    """A scenario beside its own URDF: the shown text works from any folder."""
    folder = tmp_path / "mine"
    folder.mkdir()
    urdf = scenario_dir().parent / "urdf" / "planar_2link.urdf"
    (folder / "arm.urdf").write_text(urdf.read_text(encoding="utf-8"), encoding="utf-8")
    text = _paper_toml_text().replace('urdf = "planar_2link.urdf"', 'urdf = "arm.urdf"')
    (folder / "s.toml").write_text(text, encoding="utf-8")
    assert main(["show", str(folder / "s.toml")]) == 0
    shown = capsys.readouterr().out
    assert f"urdf = {json.dumps(str((folder / 'arm.urdf').resolve()))}" in shown
    elsewhere = tmp_path / "elsewhere.toml"
    elsewhere.write_text(shown, encoding="utf-8")
    assert load_scenario(elsewhere).urdf_path() == (folder / "arm.urdf").resolve()


def test_cli_show_of_a_bad_scenario_is_one_line(capsys):
    assert main(["show", "papr"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'paper'" in err
    _one_line_error(err, "show")


def test_the_console_script_and_the_module_run(tmp_path):
    """``impedance`` (the installed script) and ``python -m impedance.cli``."""
    script = Path(sys.executable).parent / "impedance"
    for argv in ([str(script), "list"], [sys.executable, "-m", "impedance.cli", "list"]):
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=120, cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.split()[0] == sorted(list_scenarios())[0]


# ------------------------------------------------------------ run


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "disturbed"
    argv = ["run", "paper_disturbed", "--out", str(out), "--set", "simulation.horizon=1.0"]
    code = main([*argv, "--csv", "--figures", "png,svg"])
    return code, out


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_writes_everything(cli_run):
    code, out = cli_run
    assert code == 0
    figures = {f"{stem}.{ext}" for stem in FIGURES for ext in ("png", "svg")}
    expected = {"result.npz", "meta.json", "result.csv", *figures}
    assert expected <= {p.name for p in out.iterdir()}
    assert "playback.html" not in {p.name for p in out.iterdir()}  # only with --html
    for name in expected:
        assert (out / name).stat().st_size > 0, name
    assert _no_temp_files(out)
    res = SimulationResult.load(out)
    assert res.complete
    assert res.t[-1] == pytest.approx(1.0)
    assert res.scenario["name"] == "paper_disturbed"
    assert res.scenario["simulation"]["horizon"] == 1.0
    assert np.max(np.linalg.norm(res.f_dist, axis=1)) == pytest.approx(0.25)
    rows = (out / "result.csv").read_text().splitlines()
    assert [h.split(" [")[0] for h in rows[0].split(",")] == res.csv_columns()
    assert len(rows) == 1 + res.n_samples
    assert (out / "position.png").read_bytes()[:8] == PNG
    assert b"<svg" in (out / "position.svg").read_bytes()[:1000]


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_prints_the_metrics_table(tmp_path, capsys):
    """A row per metric, in 100 columns; by default PNG figures, no SVG, no CSV."""
    out = tmp_path / "short"
    assert main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.2"]) == 0
    stdout = capsys.readouterr().out
    table = [line for line in stdout.splitlines() if line.startswith("|")]
    assert table[0] == "| metric | paper |"
    assert table[2] == "| window [s] | 0–0.2 |"
    assert table[3].startswith("| ‖e‖ max, window [mm] | ")
    assert max(len(line) for line in stdout.splitlines()) <= 100
    assert f"written to {out}" in stdout
    names = {p.name for p in out.iterdir()}
    assert {f"{stem}.png" for stem in FIGURES} <= names
    assert not [n for n in names if n.endswith(".svg")]
    assert "result.csv" not in names


def test_cli_run_figures_none_writes_no_image_and_export_writes_the_csv(tmp_path, capsys):
    out = tmp_path / "bare"
    argv = ["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.1"]
    assert main([*argv, "--figures", "none"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["meta.json", "result.npz"]
    capsys.readouterr()
    assert main(["export", str(out)]) == 0
    assert f"CSV written to {out / 'result.csv'}" in capsys.readouterr().out
    res = SimulationResult.load(out)
    header = (out / "result.csv").read_text().splitlines()[0].split(",")
    assert [h.split(" [")[0] for h in header] == res.csv_columns()
    assert header[:2] == ["t [s]", "q_1 [rad]"]
    assert main(["export", str(out), "--csv", str(tmp_path / "elsewhere.csv")]) == 0
    assert (tmp_path / "elsewhere.csv").read_text() == (out / "result.csv").read_text()


@pytest.mark.parametrize("value", ["jpg", "png,gif", "", "none,png"])
def test_cli_run_refuses_an_unknown_figure_format_before_any_run(tmp_path, capsys, value):
    out = tmp_path / "never"
    with pytest.raises(SystemExit) as stop:
        main(["run", "paper", "--out", str(out), "--figures", value])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "argument --figures: unknown figure format" in err
    assert "choose png, svg, png,svg or none" in err
    assert "Traceback" not in err
    assert not out.exists()


def test_cli_run_into_a_folder_that_takes_no_file_fails_before_the_run(tmp_path, capsys):
    """--csv (or any output) into a folder that cannot be written: one message,
    no simulation, nothing written (as root, permissions do not stop a write:
    a read-only mount does, or a folder whose name is taken by a file)."""
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    code = main(["run", "paper", "--out", str(blocker / "sub"), "--csv"])
    err = capsys.readouterr().err
    assert code == 2
    _one_line_error(err, "run")
    assert "a_file" in err
    assert blocker.read_text() == "x"


def test_cli_run_whose_outputs_fail_leaves_no_complete_result(tmp_path, capsys, monkeypatch):
    """The run is saved, then a figure cannot be drawn: exit 2 with one line,
    and the saved result reads as incomplete, with the reason."""
    save = importlib.import_module("impedance.plotting.save")

    def broken(*args, **kwargs):
        raise InvalidInputError("the figure could not be drawn")

    monkeypatch.setattr(save, "save_figure", broken)
    out = tmp_path / "half"
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.1"])
    err = capsys.readouterr().err
    assert code == 2
    _one_line_error(err, "run")
    res = SimulationResult.load(out)
    assert not res.complete
    assert "writing the outputs failed after the run: the figure could not be drawn" in res.message
    assert res.t[-1] == pytest.approx(0.1)  # the run itself is kept


def test_cli_run_whose_metrics_fail_saves_nothing(tmp_path, capsys, monkeypatch):
    """The metrics are computed before the result is saved: if they fail, no
    folder reads as a complete result."""
    result_module = importlib.import_module("impedance.results.result")

    def broken(self, *args, **kwargs):
        raise InvalidInputError("normal must be nonzero")

    monkeypatch.setattr(result_module.SimulationResult, "metrics", broken)
    out = tmp_path / "none"
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.1"])
    assert code == 2
    _one_line_error(capsys.readouterr().err, "run")
    assert not (out / "meta.json").exists()
    with pytest.raises(OutputError):
        SimulationResult.load(out)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_of_a_baseline_writes_no_gains_figure(tmp_path):
    out = tmp_path / "classical"
    argv = ["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.2"]
    assert main([*argv, "--set", "controller.kind=classical"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"position.png", "force.png", "torque.png"} <= names
    assert not any(name.startswith("gains") for name in names)
    assert SimulationResult.load(out).controller == "classical"


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_html_writes_the_player(tmp_path):
    out = tmp_path / "player"
    argv = ["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.2", "--html"]
    assert main([*argv, "--figures", "none"]) == 0  # the player is drawn whatever the figures
    page = (out / "playback.html").read_text(encoding="utf-8")
    assert "<html" in page[:2000].lower()
    assert len(page) > 10_000


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_repeated_set_and_a_toml_path(tmp_path):
    out = tmp_path / "set"
    argv = ["run", str(PAPER_TOML), "--out", str(out), "--figures", "none"]
    argv += ["--set", "simulation.horizon=0.1", "--set", "gains.Q_a=2.0"]
    assert main(argv) == 0
    res = SimulationResult.load(out)
    assert res.scenario["gains"]["Q_a"] == 2.0
    assert res.t[-1] == pytest.approx(0.1)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_run_default_output_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper", "--set", "simulation.horizon=0.05", "--figures", "none"]) == 0
    assert SimulationResult.load(tmp_path / "out" / "paper").t[-1] == pytest.approx(0.05)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_refuses_to_overwrite_without_force(cli_run, tmp_path, capsys):
    code, src = cli_run
    assert code == 0
    out = tmp_path / "copy"
    shutil.copytree(src, out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.5"])
    err = capsys.readouterr().err
    assert code == 2
    assert "already holds a result" in err
    assert err.rstrip().endswith("pass --force to replace it")
    assert "overwrite=True" not in err  # the Python argument, not the flag
    _one_line_error(err, "run")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before

    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.5", "--force"])
    assert code == 0
    res = SimulationResult.load(out)
    assert res.scenario["name"] == "paper"
    assert res.t[-1] == pytest.approx(0.5)
    # the earlier run's CSV and SVG figures are gone with it: nothing stale
    assert not (out / "result.csv").exists()
    assert not list(out.glob("*.svg"))
    assert (out / "position.png").exists()
    assert _no_temp_files(out)


def test_cli_unwritable_output(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    out = blocker / "result"
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.05"])
    err = capsys.readouterr().err
    assert code == 2
    assert "error" in err
    assert str(blocker) in err
    assert "Traceback" not in err
    assert blocker.read_text() == "not a folder"
    assert [p.name for p in tmp_path.iterdir()] == ["a_file"]


def test_cli_saves_partial_result_of_a_failed_run(tmp_path, capsys):
    text = _paper_toml_text()
    assert "\nA_hat0 = 45.0" in text
    assert "\nhorizon = 10.0" in text
    text = text.replace("\nA_hat0 = 45.0", "\nA_hat0 = -50.0").replace(
        "\nhorizon = 10.0", "\nhorizon = 3.0"
    )
    toml = tmp_path / "unstable.toml"
    toml.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    code = main(["run", str(toml), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err
    assert "partial result (incomplete) written to" in err
    assert "singularity" in err
    t_fail = float(re.search(r"stopped after t = ([0-9.e+-]+) s", err).group(1))
    res = SimulationResult.load(out)
    assert res.complete is False
    assert res.message
    assert res.t[-1] <= t_fail + 1e-12
    assert res.t[-1] < 3.0
    assert _no_temp_files(out)
    # Running the same again into the same folder is refused, the partial result kept.
    before = (out / "meta.json").read_bytes()
    assert main(["run", str(toml), "--out", str(out)]) == 2
    assert "already holds a result" in capsys.readouterr().err
    assert (out / "meta.json").read_bytes() == before


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "simulation.horizn=1.0"], "did you mean 'simulation.horizon'"),
        (["--set", "gains.Qa=2.0"], "did you mean 'gains.Q_a'"),
        (["--set", "simulation.horizon"], "--set expects key=value"),
        (["--set", "=1.0"], "--set expects key=value"),
        (["--set", "desired.offset=[0.0, 0.35, 0.0]"], "desired.offset: expected 2 numbers"),
    ],
)
def test_cli_bad_set(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    code = main(["run", "paper", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    _one_line_error(err, "run")
    assert not out.exists()  # nothing written


def test_cli_unknown_scenario(tmp_path, capsys):
    assert main(["run", "papr", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'paper'" in err
    _one_line_error(err, "run")


def test_cli_binary_scenario_file(cli_run, tmp_path, capsys):
    """A result.npz given where a scenario is expected: one line, no traceback."""
    _, out = cli_run
    assert main(["run", str(out / "result.npz"), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "not a text file" in err
    _one_line_error(err, "run")


@pytest.mark.parametrize(
    ("error", "what"), [(MemoryError, "out of memory"), (RecursionError, "nested too deeply")]
)
def test_resource_exhaustion_is_one_line_not_a_traceback(monkeypatch, capsys, error, what):
    def exhausted(args):
        raise error

    monkeypatch.setattr(importlib.import_module("impedance.cli.commands"), "cmd_list", exhausted)
    assert main(["list"]) == 2
    err = capsys.readouterr().err
    _one_line_error(err, "list")
    assert what in err
    assert "docs/errors.md" in err


def test_ctrl_c_is_exit_130(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(importlib.import_module("impedance.cli.commands"), "cmd_list", interrupted)
    assert main(["list"]) == 130
    assert capsys.readouterr().err == "impedance list: interrupted\n"


# ------------------------------------------------------------ paper


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_paper_writes_the_figures_players_and_metrics(tmp_path, monkeypatch, capsys):
    """`impedance paper` on both paper scenarios, shortened to 0.2 s (the full
    runs are tests/sim/test_paper_claims.py's)."""
    module = importlib.import_module("impedance.scenario.scenario")
    real = module.load_scenario
    monkeypatch.setattr(
        module, "load_scenario", lambda name: real(name).with_overrides({"simulation.horizon": 0.2})
    )
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    for number, stem in [(2, "position"), (3, "force"), (4, "torque")]:
        assert (out / f"fig{number}_{stem}.png").read_bytes()[:8] == PNG
        assert (out / f"fig{number + 3}_{stem}.png").stat().st_size > 1000
        assert not (out / f"fig{number + 3}_{stem}.svg").exists()  # SVG only when asked
    for name in ("paper", "paper_disturbed"):
        for figure in ("gains", "path", "lyapunov"):
            assert (out / f"{figure}_{name}.png").read_bytes()[:8] == PNG
        res = SimulationResult.load(out / name)
        assert res.scenario["name"] == name
        assert (out / name / "playback.html").stat().st_size > 10_000
        assert not (out / name / "result.csv").exists()  # only with --csv
        assert f"{name}: " in stdout
        assert " evaluations" in stdout
    table = (out / "metrics.md").read_text()
    assert table.startswith("| metric | paper | paper_disturbed |\n")
    assert "\n| window [s] | 0–0.2 | 0–0.2 |\n" in table
    assert table.strip() in stdout
    # a second time without --force is refused before any run; with it, redone
    capsys.readouterr()
    assert main(["paper", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "pass --force to replace it" in err
    assert "overwrite=True" not in err
    _one_line_error(err, "paper")
    # (the figures of the first run are this test's; the redo only has to replace the runs)
    before = {
        name: (out / name / "result.npz").stat().st_mtime_ns
        for name in ("paper", "paper_disturbed")
    }
    assert main(["paper", "--out", str(out), "--force", "--figures", "none"]) == 0
    for name, stamp in before.items():
        assert (out / name / "result.npz").stat().st_mtime_ns != stamp
        assert (out / name / "playback.html").stat().st_size > 10_000


def test_cli_paper_runs_the_two_paper_scenarios():
    assert [name for name, _ in cli.PAPER_RUNS] == ["paper", "paper_disturbed"]
    assert dict(cli.PAPER_RUNS) == {"paper": (2, 3, 4), "paper_disturbed": (5, 6, 7)}
    assert build_parser().parse_args(["paper"]).out == "out/paper"


# ------------------------------------------------------------ view


def test_cli_view_html(cli_run, tmp_path, capsys):
    _, out = cli_run
    page = tmp_path / "player.html"
    assert main(["view", str(out), "--html", str(page), "--fps", "10"]) == 0
    assert f"player written to {page}" in capsys.readouterr().out
    assert page.stat().st_size > 10_000


def test_cli_view_live_passes_every_flag(cli_run, monkeypatch):
    _, out = cli_run
    calls = []
    monkeypatch.setattr(
        importlib.import_module("impedance.viewer"),
        "play_live",
        lambda *args, **kwargs: calls.append((args, kwargs)),
    )
    argv = ["view", str(out), "--live", "--port", "8123", "--fps", "12", "--open"]
    assert main([*argv, "--duration", "0.5"]) == 0
    assert calls == [
        ((str(out),), {"port": 8123, "fps": 12.0, "open_browser": True, "duration": 0.5})
    ]
    calls.clear()
    assert main(["view", str(out), "--live"]) == 0
    assert calls == [
        ((str(out),), {"port": None, "fps": 30.0, "open_browser": False, "duration": None})
    ]


@pytest.mark.parametrize("args", [[], ["--html", "a.html", "--live"]], ids=["neither", "both"])
def test_cli_view_needs_exactly_one_mode(cli_run, args, capsys):
    _, out = cli_run
    with pytest.raises(SystemExit) as info:
        main(["view", str(out), *args])
    assert info.value.code == 2
    assert "--html" in capsys.readouterr().err


def test_cli_view_of_a_folder_without_a_result(tmp_path, capsys):
    assert main(["view", str(tmp_path), "--html", str(tmp_path / "p.html")]) == 2
    _one_line_error(capsys.readouterr().err, "view")
    assert not (tmp_path / "p.html").exists()


# ------------------------------------------------------------ compare


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_compare_the_readme_command(tmp_path, capsys):
    """README: impedance compare sims/paper.toml --controllers adaptive,classical,
    force-tracking --out DIR (on a 1 s horizon here)."""
    out = tmp_path / "compare"
    argv = ["compare", str(PAPER_TOML), "--controllers", "adaptive,classical,force-tracking"]
    status = main([*argv, "--set", "simulation.horizon=1.0", "--out", str(out)])
    assert status == 0
    stdout = capsys.readouterr().out
    table = (out / "metrics.md").read_text()
    assert table.strip() in stdout
    assert "results, metrics.md, metrics.csv and overlay figures written to" in stdout
    with (out / "metrics.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [row["controller"] for row in rows] == ["adaptive", "classical", "force-tracking"]
    for name in ("adaptive", "classical", "force-tracking"):
        assert SimulationResult.load(out / name).t[-1] == pytest.approx(1.0)
    assert (out / "overlay_position.png").read_bytes()[:8] == PNG


def test_cli_compare_defaults(tmp_path, monkeypatch):
    """Without --controllers compare's default (every registered kind but the
    ablations); without --out out/compare/<name>."""
    seen = {}

    def fake_compare(scenario, controllers, out, *, overwrite, formats):
        seen.update(scenario=scenario, controllers=controllers, out=out, overwrite=overwrite)
        seen["formats"] = formats
        raise SimulationError("stop here")

    monkeypatch.setattr(
        importlib.import_module("impedance.studies.comparison"), "compare", fake_compare
    )
    assert main(["compare", "paper"]) == 2
    assert seen["controllers"] is None  # compare's default: every kind but the ablations
    assert seen["out"] == Path("out") / "compare" / "paper"
    assert seen["overwrite"] is False
    assert main(["compare", "paper", "--controllers", "classical", "--force"]) == 2
    assert (seen["controllers"], seen["overwrite"]) == (["classical"], True)
    assert seen["formats"] == ("png",)
    assert main(["compare", "paper", "--figures", "svg"]) == 2
    assert seen["formats"] == ("svg",)


def test_cli_compare_help_lists_every_registered_kind():
    """The help is written out (the parser loads no controller); it names every kind."""
    sub = build_parser()._subparsers._group_actions[0].choices["compare"]
    text = " ".join(sub.format_help().split())
    for kind in CONTROLLERS:
        assert kind in text, kind
    assert "default: every registered kind but the ablations" in text


@pytest.mark.slow  # three 0.3 s runs
def test_cli_compare_runs_the_ablations_by_name(tmp_path, capsys):
    out = tmp_path / "ablation"
    kinds = "adaptive,adaptive-frozen,adaptive-c-only"
    argv = ["compare", "paper", "--controllers", kinds, "--figures", "none"]
    assert main([*argv, "--set", "simulation.horizon=0.3", "--out", str(out)]) == 0
    with (out / "metrics.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [row["controller"] for row in rows] == kinds.split(",")
    frozen = SimulationResult.load(out / "adaptive-frozen")
    assert frozen.scenario["controller"]["kind"] == "adaptive-frozen"
    assert np.ptp(frozen.diagnostics["c_hat"], axis=0).max() == 0.0
    assert np.ptp(SimulationResult.load(out / "adaptive").diagnostics["c_hat"], axis=0).max() > 0


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_compare_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = tmp_path / "cmp"
    argv = ["compare", "paper", "--controllers", "classical", "--set", "simulation.horizon=0.1"]
    argv += ["--figures", "none"]
    assert main([*argv, "--out", str(out)]) == 0
    before = (out / "classical" / "result.npz").stat().st_mtime_ns
    capsys.readouterr()
    status = main(["compare", "paper", "--controllers", "classical", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert "pass --force to replace it" in err
    assert "overwrite=True" not in err
    _one_line_error(err, "compare")
    assert (out / "classical" / "result.npz").stat().st_mtime_ns == before
    assert main([*argv, "--out", str(out), "--force"]) == 0
    assert (out / "classical" / "result.npz").stat().st_mtime_ns != before


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_compare_run_that_stops_early_is_kept_and_reported(tmp_path, monkeypatch, capsys):
    from tests.support.result_factory import make_result

    module = sys.modules["impedance.studies.comparison"]
    real = module.simulate
    partial = make_result(controller="classical", complete=False, message="the solver failed")

    def failing(scenario, **kwargs):
        if scenario["controller.kind"] == "classical":
            raise SimulationError("stopped", t_fail=1.0, result=partial)
        return real(scenario, **kwargs)

    monkeypatch.setattr(module, "simulate", failing)
    status = main(
        [
            "compare",
            "paper",
            "--controllers",
            "classical,force-tracking",
            "--set",
            "simulation.horizon=0.5",
            "--figures",
            "none",
            "--out",
            str(tmp_path),
        ]
    )
    captured = capsys.readouterr()
    assert status == 2
    assert "classical: the solver failed" in captured.err
    _one_line_error(captured.err, "compare")
    assert "| classical (incomplete) |" in captured.out
    assert not SimulationResult.load(tmp_path / "classical").complete
    assert SimulationResult.load(tmp_path / "force-tracking").complete


@pytest.mark.parametrize(
    ("names", "match"),
    [
        ("adaptive,clasical", r"unknown controller 'clasical'; did you mean 'classical'\?"),
        ("pid", "known controllers: adaptive, classical, force-tracking"),
        ("adaptive,adaptive", "more than once"),
        ("", "expected a list"),
    ],
)
def test_cli_bad_controller_names(names, match, capsys, tmp_path):
    status = main(["compare", "paper", "--controllers", names, "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert status == 2
    assert re.search(match, err)
    _one_line_error(err, "compare")
    assert not (tmp_path / "x").exists()


# ------------------------------------------------------------ sweep


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_sweep_with_every_flag(tmp_path, capsys):
    out = tmp_path / "sweep"
    argv = ["sweep", "paper", "--grid", "mismatch.mass_scale=0.8,1.2", "--grid", "gains.Q_a=1.5"]
    argv += ["--seeds", "2", "--set", "simulation.horizon=0.2", "--workers", "2"]
    argv += ["--executor", "process", "--figures", "none", "--out", str(out)]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert f"sweep: 4 runs (grid 2 x 1, seeds 0-1) into {out}; 0 already done" in captured.err
    assert "4 to run in 2 worker processes" in captured.err
    assert "sweep: 4 ran, 0 skipped, 0 incomplete;" in captured.err
    assert "] 4/4 runs" in captured.err  # the progress line
    listed = captured.out.split()
    assert str(out / "table.csv") in listed
    assert str(out / "table.md") in listed
    with (out / "table.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["mismatch.mass_scale"], r["gains.Q_a"], r["seed"]) for r in rows] == [
        ("0.8", "1.5", "0"),
        ("0.8", "1.5", "1"),
        ("1.2", "1.5", "0"),
        ("1.2", "1.5", "1"),
    ]
    assert all(float(r["window_end [s]"]) == pytest.approx(0.2) for r in rows)
    # rerun: everything is skipped, in this process
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "4 already done (skipped), 0 to run in this process" in err
    assert "sweep: 0 ran, 4 skipped" in err


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_cli_sweep_default_output_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "paper", "--seeds", "1", "--set", "simulation.horizon=0.05"]
    assert main([*argv, "--figures", "none"]) == 0
    assert (tmp_path / "out" / "sweep" / "paper" / "table.csv").exists()


def test_cli_bad_grid_key_is_one_line(capsys, tmp_path):
    status = main(["sweep", "paper", "--grid", "gains.Qa=1,2", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2
    _one_line_error(err, "sweep")
    assert "did you mean 'gains.Q_a'?" in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--grid", "gains.Q_a=nan"], "--grid gains.Q_a: values must be finite"),
        (["--grid", "gains.Q_a"], "--grid expects key=v1,v2"),
        ([], "nothing to sweep"),
        (["--seeds", "0"], "seeds must be an integer >= 1"),
        (["--seeds", "1", "--workers", "0"], "workers: expected an integer >= 1"),
        (["--seeds", "1", "--scheduler", "tcp://127.0.0.1:1"], "needs the dask executor"),
    ],
)
def test_cli_bad_sweeps_are_one_line(capsys, tmp_path, args, message):
    out = tmp_path / "never"
    status = main(["sweep", "paper", *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert message in err
    _one_line_error(err, "sweep")
    assert not out.exists()


def test_cli_a_nan_inside_a_grid_value_is_one_line(capsys, tmp_path):
    out = tmp_path / "never"
    status = main(["sweep", "paper", "--grid", "sensor.bias=[nan, 0]", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert "sensor.bias" in err
    _one_line_error(err, "sweep")
    assert not out.exists()


def test_cli_sweep_unknown_executor_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["sweep", "paper", "--seeds", "1", "--executor", "threads"])
    assert info.value.code == 2
    assert "invalid choice: 'threads'" in capsys.readouterr().err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_unreachable_scheduler_fails_fast_with_its_address(tmp_path, capsys, monkeypatch):
    pytest.importorskip("dask.distributed")
    executors = importlib.import_module("impedance.studies.sweeps.executors")
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT", "0.5s")  # the package's 3 s, shortened
    address = f"tcp://127.0.0.1:{_free_port()}"
    start = time.monotonic()
    status = main(
        [
            "sweep",
            "paper",
            "--grid",
            "gains.Q_a=1.5",
            "--executor",
            "dask",
            "--scheduler",
            address,
            "--out",
            str(tmp_path),
        ]
    )
    err = capsys.readouterr().err
    assert time.monotonic() - start < 10.0
    assert status == 2
    assert f"cannot reach the Dask scheduler at {address!r}" in err
    assert not (tmp_path / "runs").exists()
