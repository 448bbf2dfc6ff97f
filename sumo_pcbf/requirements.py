"""Requirements on a run's summary, for CI pipelines: ``collisions==0``, ``throughput_veh_per_h>=1800``.

A requirement is ``NAME OP NUMBER`` with ``OP`` one of ``== != <= >= < >``; ``NAME`` is a numeric key of
``summary.json``. :func:`check_requirements` evaluates them; :func:`junit_xml` writes the JUnit report
(one test case per requirement) that CI systems display.
"""

from __future__ import annotations

import math
import operator
import re
from dataclasses import dataclass
from typing import Any
from xml.sax.saxutils import quoteattr

from .errors import SumoPcbfError

__all__ = ["Requirement", "RequirementError", "check_requirements", "junit_xml", "parse_requirement"]

_OPS = {
    "==": operator.eq,
    "!=": operator.ne,
    "<=": operator.le,
    ">=": operator.ge,
    "<": operator.lt,
    ">": operator.gt,
}
_PATTERN = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(==|!=|<=|>=|<|>)\s*([-+0-9.eE]+|nan|inf)\s*$")


class RequirementError(SumoPcbfError, ValueError):
    """A requirement that cannot be parsed or names no numeric summary figure."""


@dataclass(frozen=True)
class Requirement:
    """``name op value``, e.g. ``collisions == 0``."""

    text: str
    name: str
    op: str
    value: float


@dataclass(frozen=True)
class Outcome:
    """One requirement evaluated on a summary."""

    requirement: Requirement
    actual: float | None
    passed: bool

    def line(self) -> str:
        mark = "ok  " if self.passed else "FAIL"
        return f"{mark} {self.requirement.text:<36} actual {self.requirement.name} = {self.actual}"


def parse_requirement(text: str) -> Requirement:
    """Parse ``NAME OP NUMBER`` or raise :class:`RequirementError` saying what is wrong."""
    m = _PATTERN.match(text)
    if not m:
        # A bare name is what the shell leaves of an unquoted NAME>=NUMBER (it reads > as a redirection).
        shell = (
            f"; quote it, e.g. --require '{text.strip()}>=1800' (unquoted, the shell takes < and > as "
            "redirections)"
            if re.fullmatch(r"\s*[A-Za-z_][A-Za-z0-9_]*\s*", text)
            else ""
        )
        raise RequirementError(
            f"--require {text!r}: expected NAME OP NUMBER with OP one of {' '.join(_OPS)}, "
            f"e.g. collisions==0{shell}"
        )
    return Requirement(text=text.strip(), name=m.group(1), op=m.group(2), value=float(m.group(3)))


def check_requirements(requirements: list[Requirement], summary: dict[str, Any]) -> list[Outcome]:
    """Evaluate every requirement; a figure that is missing or not a number fails it."""
    out = []
    for req in requirements:
        actual = summary.get(req.name)
        ok = (
            isinstance(actual, int | float) and not isinstance(actual, bool) and not math.isnan(float(actual))
        )
        passed = bool(ok and _OPS[req.op](float(actual), req.value))
        out.append(Outcome(req, actual if ok else None, passed))
    return out


def validate_names(requirements: list[Requirement], known: set[str]) -> None:
    """Refuse requirements on figures a summary never has (before spending a run on them)."""
    for req in requirements:
        if req.name not in known:
            import difflib

            close = difflib.get_close_matches(req.name, sorted(known), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise RequirementError(f"--require {req.text!r}: no summary figure {req.name!r}{hint}")


def junit_xml(outcomes: list[Outcome], suite: str, time_s: float) -> str:
    """A JUnit XML report with one test case per requirement."""
    failures = sum(not o.passed for o in outcomes)
    lines = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f"<testsuites tests={quoteattr(str(len(outcomes)))} failures={quoteattr(str(failures))}>",
        f"  <testsuite name={quoteattr(suite)} tests={quoteattr(str(len(outcomes)))} "
        f"failures={quoteattr(str(failures))} time={quoteattr(f'{time_s:.3f}')}>",
    ]
    for o in outcomes:
        name = quoteattr(o.requirement.text)
        if o.passed:
            lines.append(f"    <testcase classname={quoteattr(suite)} name={name}/>")
        else:
            msg = quoteattr(
                f"{o.requirement.name} = {o.actual}, required {o.requirement.op} {o.requirement.value:g}"
            )
            lines.append(f"    <testcase classname={quoteattr(suite)} name={name}>")
            lines.append(f"      <failure message={msg}/>")
            lines.append("    </testcase>")
    lines += ["  </testsuite>", "</testsuites>", ""]
    return "\n".join(lines)
