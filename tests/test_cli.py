"""The command line: exit codes, one-line errors without tracebacks, requirements, JUnit."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from sumo_pcbf.cli import main

REPO = Path(__file__).resolve().parents[1]
DEFAULT = (REPO / "scenarios" / "onramp.toml").read_text()
NET = (REPO / "networks" / "onramp_2lane.net.xml").as_posix()
SHORT = ["--set", "simulation.duration_s=20", "--set", "simulation.warmup_s=5"]


def scenario_file(tmp_path: Path, old: str = "", new: str = "", name: str = "s.toml") -> Path:
    text = DEFAULT.replace('net_file = "../networks/onramp_2lane.net.xml"', f'net_file = "{NET}"')
    if old:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text)
    return path


def one_line(err: str) -> str:
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    return lines[0]


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    return lines[0]


def test_check_accepts_the_shipped_scenarios(capsys):
    assert main(["check"]) == 0
    assert main(["check", str(REPO / "scenarios" / "merge_1lane.toml")]) == 0
    assert "ok" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("old", "new", "key", "words"),
    [
        ("penetration = 0.5", "penetraton = 0.5", "control.penetraton", "did you mean 'penetration'"),
        ("penetration = 0.5", "penetration = 1.5", "control.penetration", "[0, 1]"),
        ("step_length_s = 0.1", "step_length_s = 0.0", "simulation.step_length_s", ""),
        ("alpha = [0.2]", "alpha = [-0.1]", "control.styles[0].alpha", "negative"),
        (
            'net_file = "' + NET + '"',
            'net_file = "missing.net.xml"',
            "network.net_file",
            "not found",
        ),
    ],
)
def test_bad_scenario_exits_2_with_one_line_naming_file_and_key(tmp_path, capsys, old, new, key, words):
    path = scenario_file(tmp_path)
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    for command in (["check", str(path)], ["run", str(path), "--out", str(tmp_path / "out")]):
        assert main(command) == 2
        line = one_line_error(capsys)
        assert str(path.name) in line and key in line and words in line
    assert not (tmp_path / "out").exists()  # nothing ran


def test_missing_route_file_exits_2(tmp_path, capsys):
    path = scenario_file(tmp_path)
    text = re.sub(r"\[\[demand\.flows\]\].*?(?=\n\[(?!\[demand\.flows))", "", path.read_text(), flags=re.S)
    text = text.replace("[demand]", '[demand]\nroute_file = "nowhere.rou.xml"', 1)
    path.write_text(text)
    assert main(["check", str(path)]) == 2
    line = one_line_error(capsys)
    assert "demand.route_file" in line and "not found" in line


def test_bad_set_and_bad_require_exit_2(tmp_path, capsys):
    assert main(["run", "--set", "control.penetraton=0.5"]) == 2
    assert "did you mean 'penetration'" in one_line_error(capsys)
    assert main(["run", "--set", "no-equals-sign"]) == 2
    one_line_error(capsys)
    assert main(["run", "--require", "collisions=0"]) == 2
    assert "NAME OP NUMBER" in one_line_error(capsys)
    assert main(["run", "--require", "colisions==0"]) == 2
    assert "did you mean 'collisions'" in one_line_error(capsys)
    assert main(["run", "--bogus-flag"]) == 2


@pytest.mark.sumo
def test_run_with_requirements_and_junit(tmp_path, capsys):
    out, junit = tmp_path / "run", tmp_path / "report.xml"
    rc = main(["run", "--out", str(out), "--seed", "5", *SHORT, "--require", "collisions==0",
               "--require", "throughput_veh_per_h>=1e9", "--junit", str(junit)])  # fmt: skip
    assert rc == 3
    captured = capsys.readouterr()
    assert "FAIL throughput_veh_per_h>=1e9" in captured.err
    assert "ok   collisions==0" in captured.out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 5 and summary["duration_s"] == 20
    report = junit.read_text()
    assert 'tests="2" failures="1"' in report and "<failure" in report
    assert main(["run", "--out", str(out), *SHORT, "--require", "collisions==0"]) == 0


@pytest.mark.sumo
def test_simulation_failure_exits_1_and_keeps_outputs(tmp_path, capsys):
    routes = tmp_path / "broken.rou.xml"
    routes.write_text(
        '<routes><vehicle id="v" depart="0"><route edges="main_in no_such_edge"/></vehicle></routes>\n'
    )
    path = scenario_file(tmp_path)
    text = re.sub(r"\[\[demand\.flows\]\].*?(?=\n\[(?!\[demand\.flows))", "", path.read_text(), flags=re.S)
    path.write_text(text.replace("[demand]", f'[demand]\nroute_file = "{routes.as_posix()}"', 1))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), *SHORT]) == 1
    line = one_line_error(capsys)
    assert "simulation failed" in line or "SUMO did not start" in line
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["error"]
    assert (out / "sumo" / "demand.rou.xml").exists() is False and (out / "sumo" / "command.txt").exists()


# --- --sumocfg (checked by the loader: no SUMO run) ------------------------------------------------
def user_sumocfg(folder: Path, step: str = "0.2") -> Path:
    """folder/cfg/my.sumocfg: the shipped on-ramp net, two route files, step length ``step``."""
    cfg = folder / "cfg"
    cfg.mkdir(parents=True, exist_ok=True)
    for name, vtype in (("cars.rou.xml", "passenger"), ("trucks.rou.xml", "truck")):
        (cfg / name).write_text(
            f'<routes><vType id="{vtype}"/><vehicle id="{vtype}0" type="{vtype}" depart="0">'
            '<route edges="main_in merge main_out"/></vehicle></routes>\n'
        )
    path = cfg / "my.sumocfg"
    path.write_text(
        f'<configuration><input><net-file value="{NET}"/><route-files value="cars.rou.xml,trucks.rou.xml"/>'
        f'</input><time><end value="600"/><step-length value="{step}"/></time></configuration>\n'
    )
    return path


def test_check_with_sumocfg_says_what_it_took_from_it(tmp_path, capsys, monkeypatch):
    user_sumocfg(tmp_path)
    monkeypatch.chdir(tmp_path)  # --sumocfg is relative to the working directory
    assert main(["check", "--sumocfg", "cfg/my.sumocfg"]) == 0
    out = capsys.readouterr().out
    assert "(the shipped default; `sumo-pcbf init` writes an editable copy)" in out and "ok (my," in out
    taken = next(line for line in out.splitlines() if line.strip().startswith("sumocfg"))
    assert "cfg/my.sumocfg" in taken and "onramp_2lane.net.xml" in taken
    assert "2 route files" in taken and "step length 0.2 s" in taken
    assert "600 s from 0 s at 0.2 s steps" in out
    # --set beats the configuration, and the check shows it.
    assert main(["check", str(REPO / "scenarios" / "merge_1lane.toml"), "--sumocfg", "cfg/my.sumocfg",
                 "--set", "simulation.step_length_s=0.05"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "at 0.05 s steps" in out and "step length" not in out


def test_check_prints_what_it_validated(capsys):
    assert main(["check"]) == 0
    out = capsys.readouterr().out
    for fragment in (
        "network ",
        "counting    main_out at 100 m",
        "demand      2 flows",
        "0.1 s steps",
        "control ",
    ):
        assert fragment in out, out


BAD_CFGS = [
    ("<configuration><input>", None, "not well-formed XML"),
    ('<configuration><route-files value="cars.rou.xml"/></configuration>', "net-file", "option missing"),
    (
        f'<configuration><net-file value="{NET}"/><route-files value="none.rou.xml"/></configuration>',
        "route-files",
        "file not found",
    ),
]


@pytest.mark.parametrize(("body", "option", "words"), BAD_CFGS)
def test_bad_sumocfg_exits_2_with_one_line_naming_it_and_the_option(tmp_path, capsys, body, option, words):
    cfg = tmp_path / "bad.sumocfg"
    cfg.write_text(body)
    (tmp_path / "cars.rou.xml").write_text("<routes/>")
    assert main(["check", "--sumocfg", str(cfg)]) == 2
    line = one_line_error(capsys)
    assert line.startswith(f"sumo-pcbf: error: {cfg}: ") and words in line
    assert option is None or f": {option}: " in line


def test_missing_sumocfg_exits_2_before_anything_runs(tmp_path, capsys):
    for command in ("check", "run"):
        argv = [command, "--sumocfg", str(tmp_path / "none.sumocfg")]
        assert main([*argv, "--out", str(tmp_path / "out")] if command == "run" else argv) == 2
        assert (
            one_line_error(capsys)
            == f"sumo-pcbf: error: --sumocfg: file not found: {tmp_path / 'none.sumocfg'}"
        )
    assert not (tmp_path / "out").exists()


def test_sumocfg_value_refused_by_the_scenario_names_the_config(tmp_path, capsys):
    cfg = user_sumocfg(tmp_path, step="2")
    assert main(["check", "--sumocfg", str(cfg)]) == 2
    line = one_line_error(capsys)
    assert (
        "simulation.step_length_s: must be in (0, 1], got 2.0" in line
        and f"(from {cfg}: step-length '2')" in line
    )


@pytest.mark.sumo
def test_terminal_summary_warns_when_anything_unsafe_happened(tmp_path, capsys):
    """SUMO's own drivers (controller sumo, every vehicle designated) come within a 20 m radius:
    the run says so in a WARNING line, and a clean run prints none."""
    short = ["--set", "simulation.duration_s=60", "--set", "simulation.warmup_s=0"]
    unsafe = ["--set", 'control.controller="sumo"', "--set", "control.penetration=1.0"]
    unsafe += ["--set", "control.r_safe_m=20.0", "--set", "adaptive.reference_gap_m=30.0"]
    assert main(["run", "--out", str(tmp_path / "a"), *short, *unsafe]) == 0
    out = capsys.readouterr().out
    warning = [line for line in out.splitlines() if "WARNING" in line]
    assert len(warning) == 1 and "safe_set_violations" in warning[0]
    assert main(["run", "--out", str(tmp_path / "b"), *short]) == 0
    assert "WARNING" not in capsys.readouterr().out


def test_init_writes_an_editable_copy_that_run_and_check_use_there(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["init", "mine"]) == 0
    out = capsys.readouterr().out
    assert "wrote mine/scenarios/onramp.toml" in out and "cd mine && sumo-pcbf check" in out
    for name in ("scenarios/onramp.toml", "scenarios/README.md", "networks/onramp_2lane.net.xml"):
        assert (tmp_path / "mine" / name).is_file(), name
    # A second init refuses to overwrite the user's edits.
    assert main(["init", "mine"]) == 2
    assert "exists already" in one_line(capsys.readouterr().err)
    # In that folder, run and check use its scenario: an edit shows, with the path as the user knows it.
    monkeypatch.chdir(tmp_path / "mine")
    scenario = Path("scenarios/onramp.toml")
    scenario.write_text(scenario.read_text().replace("penetration = 0.5", "penetration = 5.0"))
    assert main(["check"]) == 2
    err = one_line(capsys.readouterr().err)
    assert err.startswith("sumo-pcbf: error: scenarios/onramp.toml: control.penetration:"), err
    scenario.write_text(scenario.read_text().replace("penetration = 5.0", "penetration = 0.25"))
    assert main(["check"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("scenario: scenarios/onramp.toml\n") and "penetration 0.25" in out
    assert main(["init", "--force"]) == 0  # --force: back to the shipped copy
    assert main(["check"]) == 0 and "penetration 0.5" in capsys.readouterr().out


def test_usage_errors_are_one_line(capsys):
    assert main(["check", "--set"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "argument --set: expected one argument" in line and "sumo-pcbf check --help" in line
    assert main(["nope"]) == 2
    assert "invalid choice" in one_line(capsys.readouterr().err)


def test_demo_shows_a_safe_follower_beside_one_that_cannot_brake_enough(capsys):
    from sumo_pcbf.demo import run_demo

    assert main(["demo"]) == 0
    out = capsys.readouterr().out
    able, limited = run_demo(a_min=-9.0), run_demo(a_min=-5.0)
    assert able.safe_set_violations == 0 and limited.safe_set_violations > 0
    assert f"safe-set violations  {limited.safe_set_violations:9d}" in out
    assert "ignores braking limits" in " ".join(out.split())
    assert able.alpha_estimated == pytest.approx(able.alpha_true, rel=1e-9) and able.estimate_converged


def test_demo_explanation_follows_its_figures(monkeypatch):
    """The sentence on why one follower leaves the safe set is printed only when the figures say so."""
    import dataclasses

    from sumo_pcbf import demo

    real = demo.run_demo
    monkeypatch.setattr(
        demo,
        "run_demo",
        lambda dt, a_min: dataclasses.replace(real(dt=dt, a_min=a_min), safe_set_violations=0),
    )
    text = " ".join(demo.demo_lines())
    assert "ignores braking limits" not in text and "Safe-set violations: 0 with braking down to -9" in text


def test_an_unquoted_requirement_gets_a_hint_about_quoting(tmp_path, capsys, monkeypatch):
    """bash turns --require throughput_veh_per_h>=1800 into the bare name (and a file '=1800')."""
    import subprocess
    import sys

    monkeypatch.chdir(tmp_path)
    cli = Path(sys.executable).with_name("sumo-pcbf")
    done = subprocess.run(
        f"{cli} run --require throughput_veh_per_h>=1800", shell=True, capture_output=True, text=True
    )
    assert done.returncode == 2
    line = one_line(done.stderr)
    assert "quote it" in line and "'throughput_veh_per_h>=1800'" in line


def test_output_into_a_closed_pipe_is_not_a_traceback():
    """``sumo-pcbf check | head -1``: the reader closes the pipe; the command stops quietly."""
    import subprocess
    import sys

    cli = Path(sys.executable).with_name("sumo-pcbf")
    done = subprocess.run(
        ["bash", "-c", f"{cli} check | head -1; exit ${{PIPESTATUS[0]}}"], capture_output=True, text=True
    )
    assert done.stdout.startswith("scenario: ") and "Traceback" not in done.stderr, done.stderr
    assert done.returncode in (0, 141)
