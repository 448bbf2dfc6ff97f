"""Fuzzed inputs never crash the command line: scenario files, ``--set`` strings, sweep files and
``--require`` expressions drawn at random (hypothesis), from the shipped files' own keys.

Whatever the input, ``sumo-pcbf check`` / ``sweep --dry-run`` / ``run`` exit 0 or 2, never print a
traceback, and on 2 print one line that names the file and, where one key is at fault, that key.
No simulation runs here: every input is refused or accepted before SUMO starts.
"""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from sumo_pcbf import cli
from sumo_pcbf.experiments.sweep import toml_literal

REPO = Path(__file__).resolve().parents[1]
DEFAULT = REPO / "scenarios" / "onramp.toml"
STUDY = REPO / "scenarios" / "studies" / "onramp_throughput.toml"
# FUZZ_EXAMPLES=2000 for a longer hunt than CI's.
FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", 150)),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


# --- a TOML writer for the generated documents: the package's own literal writer --------------
def _literal(value) -> str:
    return toml_literal(value)


def to_toml(doc: dict) -> str:
    """Every key as one quoted dotted assignment at the top level (valid TOML for any nesting)."""
    lines = []

    def emit(prefix: list[str], value) -> None:
        if isinstance(value, dict) and value:
            for key, sub in value.items():
                emit([*prefix, key], sub)
        else:
            lines.append(".".join(toml_literal(str(k)) for k in prefix) + " = " + _literal(value))

    for key, value in doc.items():
        emit([key], value)
    return "\n".join(lines) + "\n"


def _leaves(doc, prefix=()):
    """(path, value) of every leaf; list entries are addressed by index."""
    if isinstance(doc, dict):
        for key, value in doc.items():
            yield from _leaves(value, (*prefix, key))
    elif isinstance(doc, list) and doc and all(isinstance(v, dict) for v in doc):
        for i, value in enumerate(doc):
            yield from _leaves(value, (*prefix, i))
    else:
        yield prefix, doc


def _set(doc, path, value):
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def _scenario_doc(path: Path = DEFAULT) -> dict:
    doc = tomllib.loads(path.read_text())
    # Paths in the document are relative to its file: make them absolute for a copy elsewhere.
    doc["network"]["net_file"] = str((path.parent / doc["network"]["net_file"]).resolve())
    return doc


SCENARIO_LEAVES = [p for p, _ in _leaves(_scenario_doc()) if "net_file" not in p]

# Any text a TOML file can hold (surrogates cannot be written as UTF-8, so no file has them).
texts = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12)
scalars = st.one_of(
    st.booleans(),
    st.integers(),
    st.integers(min_value=10**18, max_value=10**30).map(lambda x: x if x < 2**63 else 2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    texts,
)
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=4),
    st.dictionaries(texts.filter(bool), scalars, max_size=3),
)


def _misspell(draw, key: str) -> str:
    if len(key) < 2:
        return key + "x"
    i = draw(st.integers(0, len(key) - 2))
    how = draw(st.sampled_from(["drop", "swap", "double", "upper"]))
    if how == "drop":
        return key[:i] + key[i + 1 :]
    if how == "swap":
        return key[:i] + key[i + 1] + key[i] + key[i + 2 :]
    if how == "double":
        return key[: i + 1] + key[i] + key[i + 1 :]
    return key[:i] + key[i].upper() + key[i + 1 :]


@st.composite
def mutated_scenarios(draw):
    """(document, the dotted key at fault or None) from one to three mutations of the default."""
    doc = _scenario_doc()
    blamed = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "unknown", "misspelt", "nested", "drop"]))
        path = draw(st.sampled_from(SCENARIO_LEAVES))
        if kind == "value":
            _set(doc, path, draw(values))
            blamed.append(path)
        elif kind == "unknown":
            table = path[:-1]
            name = draw(st.from_regex(r"[a-z][a-z_]{0,10}", fullmatch=True))
            _set(doc, (*table, name), draw(scalars))
            blamed.append((*table, name))
        elif kind == "misspelt":
            node = doc
            for key in path[:-1]:
                node = node[key]
            wrong = _misspell(draw, str(path[-1]))
            if path[-1] in node and wrong != path[-1] and wrong not in node:
                node[wrong] = node.pop(path[-1])
                blamed.append((*path[:-1], wrong))
        elif kind == "nested":
            deep: dict = {"x": 1}
            for i in range(draw(st.integers(2, 60))):
                deep = {f"k{i}": deep}
            _set(doc, (*path[:-1], "deep"), deep)
            blamed.append((*path[:-1], "deep"))
        else:
            node = doc
            for key in path[:-1]:
                node = node[key]
            if node.pop(path[-1], None) is not None:
                blamed.append(path)
    return doc, blamed


def _dotted(path) -> str:
    out = ""
    for key in path:
        out += f"[{key}]" if isinstance(key, int) else (("." if out else "") + str(key))
    return out


def _one_clean_line(err: str) -> str:
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _check(capsys, *args) -> tuple[int, str]:
    code = cli.main(list(args))
    out, err = capsys.readouterr()
    assert code in (0, 2), (code, out, err)
    if code == 2:
        return code, _one_clean_line(err)
    assert "Traceback" not in err
    return code, ""


# --- scenario files ------------------------------------------------------------------------------
@FUZZ
@given(mutated_scenarios())
def test_mutated_scenario_files_exit_0_or_2_with_one_line_naming_file_and_key(tmp_path, capsys, case):
    doc, blamed = case
    path = tmp_path / "fuzzed.toml"
    path.write_text(to_toml(doc))
    code, line = _check(capsys, "check", str(path))
    if code == 2:
        assert str(path) in line, line
        if len(blamed) == 1:  # one key at fault: the message names it
            path = blamed[0]
            names = [_dotted(path[:k]) for k in range(len(path), 0, -1)]
            # The key itself, a table it is in, or an entry of it (``route[0]`` of a bad ``route``).
            ends = (":", " ", "[", ".")
            assert any(f"{name}{end}" in line for name in names for end in ends), (names, line)


@FUZZ
@given(st.binary(max_size=200))
def test_arbitrary_bytes_as_a_scenario_file_exit_2_naming_the_file(tmp_path, capsys, data):
    path = tmp_path / "bytes.toml"
    path.write_bytes(data)
    code, line = _check(capsys, "check", str(path))
    assert code == 2  # no byte string of this size is a complete scenario
    assert str(path) in line


def test_an_empty_file_and_a_non_utf8_file_are_refused_in_one_line(tmp_path, capsys):
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    code, line = _check(capsys, "check", str(empty))
    assert code == 2 and str(empty) in line
    latin = tmp_path / "latin1.toml"
    latin.write_bytes('name = "Stra\xdfe"\n'.encode("latin-1"))
    code, line = _check(capsys, "check", str(latin))
    assert code == 2 and str(latin) in line and "UTF-8" in line


@FUZZ
@given(
    st.sampled_from([_dotted(p) for p in SCENARIO_LEAVES] + ["control.nope", "x", "", ".", "a..b"]),
    st.one_of(
        st.text(max_size=20),
        st.sampled_from(["nan", "inf", "-inf", "1e400", "[1, 2", "{a = 1}", '"x"', "true", "0x10"]),
    ),
)
def test_set_strings_exit_0_or_2_with_one_line(capsys, key, value):
    assume("\x00" not in value)
    code, line = _check(capsys, "check", "--set", f"{key}={value}")
    if code == 2:
        assert key.strip(". ") == "" or key.split(".")[0] in line or "--set" in line, line


@FUZZ
@given(st.text(max_size=30))
def test_set_without_or_with_odd_equals_signs(capsys, text):
    assume("\x00" not in text)
    _check(capsys, "check", "--set", text)


# --- sweep files ---------------------------------------------------------------------------------
def _sweep_doc() -> dict:
    doc = tomllib.loads(STUDY.read_text())
    doc["base"] = str(DEFAULT)
    return doc


SWEEP_LEAVES = [p for p, _ in _leaves(_sweep_doc()) if p != ("base",)]


@st.composite
def mutated_sweeps(draw):
    doc = _sweep_doc()
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "unknown", "grid", "drop"]))
        path = draw(st.sampled_from(SWEEP_LEAVES))
        if kind == "value":
            _set(doc, path, draw(values))
        elif kind == "unknown":
            _set(doc, (*path[:-1], draw(st.from_regex(r"[a-z][a-z_.]{0,12}", fullmatch=True))), draw(scalars))
        elif kind == "grid":
            key = draw(st.sampled_from([_dotted(p) for p in SCENARIO_LEAVES] + ["control.nope"]))
            doc.setdefault("grid", {})[key] = draw(st.lists(scalars, max_size=3))
        else:
            node = doc
            for key in path[:-1]:
                node = node[key]
            node.pop(path[-1], None)
    return doc


@FUZZ
@given(mutated_sweeps())
def test_mutated_sweep_files_exit_0_or_2_with_one_line_naming_the_file(tmp_path, capsys, doc):
    path = tmp_path / "fuzzed_sweep.toml"
    path.write_text(to_toml(doc))
    code, line = _check(capsys, "sweep", str(path), "--dry-run")
    if code == 2:
        assert str(path) in line or str(DEFAULT) in line, line


@FUZZ
@given(st.binary(max_size=200))
def test_arbitrary_bytes_as_a_sweep_file_exit_2(tmp_path, capsys, data):
    path = tmp_path / "bytes_sweep.toml"
    path.write_bytes(data)
    code, line = _check(capsys, "sweep", str(path), "--dry-run")
    assert code == 2 and str(path) in line


# --- --require expressions -----------------------------------------------------------------------
REQUIREMENT = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(==|!=|<=|>=|<|>)\s*(\S+)\s*$")


@FUZZ
@given(
    st.one_of(
        st.text(max_size=30),
        st.builds(
            lambda name, op, number: f"{name}{op}{number}",
            st.sampled_from(["collisions", "throughput_veh_per_h", "nope", "status", "1x", ""]),
            st.sampled_from(["==", "!=", "<=", ">=", "<", ">", "=", "=>", ""]),
            st.one_of(st.floats().map(repr), st.sampled_from(["nan", "inf", "1e999", "x", ""])),
        ),
    )
)
def test_require_expressions_exit_2_with_one_line_before_any_run(capsys, text):
    """A bad requirement is refused before the run; a good one gets as far as the scenario, whose
    ``--set`` here is bad on purpose, so no simulation starts either way."""
    assume("\x00" not in text)
    code = cli.main(["run", "--require", text, "--set", "simulation.duration_s=-1"])
    out, err = capsys.readouterr()
    assert code == 2, (out, err)
    line = _one_clean_line(err)
    if "simulation.duration_s" not in line:
        assert "require" in line.lower() or text.strip() in line or "summary" in line, line


@pytest.mark.parametrize("text", ["collisions==0", "throughput_veh_per_h >= 1800", "min_pair_distance_m>7.5"])
def test_good_requirements_pass_on_to_the_scenario(capsys, text):
    assert cli.main(["run", "--require", text, "--set", "simulation.duration_s=-1"]) == 2
    assert "simulation.duration_s" in capsys.readouterr().err
