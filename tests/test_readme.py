"""The README's commands run as written: its shell lines and Python blocks, in order, in a fresh copy of
the repository with the Quickstart's virtual environment (CI runs the Quickstart lines themselves).

- A usage line (it has ``[OPTIONAL]`` parts or an upper-case placeholder such as ``DIR``) is checked
  against the command line: the subcommand exists and names every option the line shows.
- Every other line runs in bash and must exit 0; a line whose comment says how long it takes
  (``# about 2 min``) runs only with ``SUMO_PCBF_SLOW_DOCS=1`` (the whole README then takes about 10
  minutes) and is otherwise reported as skipped.
- Every ```` ```python ```` block runs as a script and must exit 0.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
SLOW = os.environ.get("SUMO_PCBF_SLOW_DOCS") == "1"
PLACEHOLDER = re.compile(r"\[|\b(SCENARIO|DIR|FILE|SWEEP\.toml|NAME|EXPR|N|I/N|KEY=VALUE)\b")
# Lines of the README's indented blocks that are program output, not commands.
COMMAND_START = (".venv/bin/", "sumo-pcbf ", "xvfb-run ")


def readme_shell_lines() -> list[tuple[int, str]]:
    """(line number, command) of every indented command line outside the Quickstart."""
    out = []
    for number, line in enumerate((REPO / "README.md").read_text().splitlines(), 1):
        if not line.startswith("    ") or line.startswith("    $ "):
            continue
        text = line[4:]
        if text.startswith(COMMAND_START):
            out.append((number, text))
    return out


def readme_python_blocks() -> list[tuple[int, str]]:
    text = (REPO / "README.md").read_text()
    blocks = re.finditer(r"```python\n(.*?)```", text, re.S)
    return [(text[: m.start()].count("\n") + 1, m.group(1)) for m in blocks]


def _is_usage(command: str) -> bool:
    return PLACEHOLDER.search(command.split("#", 1)[0]) is not None


def _is_slow(command: str) -> bool:
    return re.search(r"#.*\babout \d+ (min|s)\b", command) is not None


@pytest.fixture(scope="module")
def fresh_copy(tmp_path_factory) -> Path:
    """The repository's tracked files (as a fresh clone has them), with the test's virtual environment."""
    dest = tmp_path_factory.mktemp("clone") / "repo"
    files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, check=True).stdout.split(
        b"\0"
    )
    for name in filter(None, files):
        src = REPO / name.decode()
        if src.is_file():
            target = dest / name.decode()
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target)
    (dest / ".venv").symlink_to(VENV_BIN.parent)  # with its pyvenv.cfg: python finds the venv
    return dest


def _run(command: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)
    return subprocess.run(
        ["bash", "-c", command], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


def test_the_readme_has_commands_and_python_blocks():
    lines = readme_shell_lines()
    assert len(lines) >= 10 and len(readme_python_blocks()) >= 2
    assert any(_is_usage(c) for _, c in lines) and any(not _is_usage(c) for _, c in lines)


@pytest.mark.sumo
@pytest.mark.slow
def test_every_readme_command_runs_as_written(fresh_copy):
    skipped, failures = [], []
    for number, command in readme_shell_lines():
        if _is_usage(command):
            words = command.split("#", 1)[0].split()
            # The subcommand, and its own subcommand where it has one (``network build``).
            subs = []
            for word in words[1:3]:
                if not re.fullmatch(r"[a-z]+", word):
                    break
                subs.append(word)
            if not subs or not words[0].endswith("sumo-pcbf"):
                continue
            sub = " ".join(subs)
            helped = _run(f".venv/bin/sumo-pcbf {sub} --help", fresh_copy)
            if helped.returncode != 0:
                message = f"`sumo-pcbf {sub} --help` failed: {helped.stderr[-300:]}"
                failures.append(f"README.md:{number}: {message}")
                continue
            for option in re.findall(r"(--[a-z][a-z-]*)", command.split("#", 1)[0]):
                if option not in helped.stdout:
                    failures.append(f"README.md:{number}: sumo-pcbf {sub} has no option {option}")
            continue
        if _is_slow(command) and not SLOW:
            skipped.append(number)
            continue
        done = _run(command, fresh_copy)
        if done.returncode != 0:
            failures.append(f"README.md:{number}: `{command}` exited {done.returncode}: {done.stderr[-500:]}")
    assert not failures, "\n".join(failures)
    if skipped:
        print(f"slow README lines {skipped} not run (SUMO_PCBF_SLOW_DOCS=1 runs them)")


@pytest.mark.sumo
@pytest.mark.slow
def test_every_readme_python_block_runs(fresh_copy):
    for number, code in readme_python_blocks():
        script = fresh_copy / f"readme_block_{number}.py"
        script.write_text(code)
        done = _run(f".venv/bin/python {script.name}", fresh_copy)
        assert done.returncode == 0, f"README.md:{number}: the Python block failed:\n{done.stderr[-1500:]}"
