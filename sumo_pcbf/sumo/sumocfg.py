"""SUMO configuration files (``.sumocfg``), read the way SUMO reads them, without SUMO.

A SUMO configuration is an XML file whose root element is ``<configuration>`` (what netedit and
SUMO's ``--save-configuration`` write is ``<sumoConfiguration>``); its section elements
(``<input>``, ``<time>``, ``<processing>``, ...) only group the options. Every element with a
``value`` (or its short form ``v``) attribute sets the option of the element's name, at any depth::

    <configuration>
        <input>
            <net-file value="city.net.xml"/>
            <route-files value="cars.rou.xml,trucks.rou.xml"/>
            <additional-files value="tls.add.xml"/>
        </input>
        <time>
            <begin value="0"/> <end value="3600"/> <step-length value="0.2"/>
        </time>
    </configuration>

:func:`read_sumocfg` follows SUMO 1.28's rules (checked against ``sumo --save-configuration``):

- option names may be synonyms (``n``/``net`` for ``net-file``, ``r``/``routes``, ``a``/``additional``,
  ``b``, ``e``, ``c``); :attr:`SumoConfig.options` holds them under the full name;
- an empty value leaves the option unset; an option set twice is an error;
- ``${NAME}`` is replaced by the environment variable ``NAME`` (a value that is empty only
  after that is an error, as in SUMO);
- file lists are separated by commas (not spaces: a space belongs to the file name), each name is
  trimmed and ``%20``-style escapes are decoded; relative paths are relative to the folder of the
  ``.sumocfg`` file, not to the working directory;
- times are seconds (``12.5``, ``1e3``) or ``[D:]H:M:S`` (``1:00:00``); an ``end`` below 0 means
  "no end" (SUMO's default ``-1``).

Every problem is a :class:`~sumo_pcbf.errors.ScenarioError` on one line that names the file and the
SUMO option, e.g. ``my.sumocfg: route-files: file not found: trucks.rou.xml``.

This module imports no SUMO code (plain ElementTree), so ``sumo-pcbf check`` works without SUMO.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote

from ..errors import ScenarioError

__all__ = ["CONFIG_ROOTS", "OPTION_SYNONYMS", "SumoConfig", "parse_time", "read_sumocfg", "split_file_list"]

# Root elements SUMO writes for its own configurations.
CONFIG_ROOTS: tuple[str, ...] = ("configuration", "sumoConfiguration")
# Short names SUMO (1.28) accepts for the options this module interprets.
OPTION_SYNONYMS: dict[str, str] = {
    "n": "net-file",
    "net": "net-file",
    "r": "route-files",
    "routes": "route-files",
    "a": "additional-files",
    "additional": "additional-files",
    "b": "begin",
    "e": "end",
    "c": "configuration-file",
}
# What other SUMO files are when they are given where a configuration belongs.
_OTHER_ROOTS = {
    "net": "a SUMO network",
    "routes": "a SUMO route file",
    "additional": "a SUMO additional file",
}
_ENV = re.compile(r"\$\{(.+?)\}")
_SPECIAL_ENV = {"LOCALTIME", "UTC"}  # SUMO fills these in for output file names itself


@dataclass(frozen=True)
class SumoConfig:
    """A SUMO configuration file, as SUMO would read it.

    Attributes:
        path: The ``.sumocfg`` file (absolute).
        net_file: ``net-file`` (absolute), ``None`` when the file sets none.
        route_files: ``route-files``, every one of them in order (absolute).
        additional_files: ``additional-files``, in order (absolute).
        step_length_s: ``step-length`` [s], ``None`` when not set.
        begin_s: ``begin`` [s], ``None`` when not set (SUMO's default is 0).
        end_s: ``end`` [s], ``None`` when not set or below 0 (no end).
        time_to_teleport_s: ``time-to-teleport`` [s] as written (SUMO: <= 0 never teleports).
        seed: ``seed``, ``None`` when not set.
        options: Every option of the file: full option name -> value (after ``${NAME}``
            substitution, file names not yet resolved), in file order.
    """

    path: Path
    net_file: Path | None
    route_files: tuple[Path, ...] = ()
    additional_files: tuple[Path, ...] = ()
    step_length_s: float | None = None
    begin_s: float | None = None
    end_s: float | None = None
    time_to_teleport_s: float | None = None
    seed: int | None = None
    options: dict[str, str] = field(default_factory=dict)


def _show(path: Path) -> str:
    """``path`` relative to the working directory when it lies below it, else as it is."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError):
        return str(path)


def parse_time(text: str) -> float:
    """A SUMO time value in seconds: ``"12.5"``, ``"1e3"`` or ``"[D:]H:M:S"`` (``"1:00:00"``).

    Raises ``ValueError`` for anything SUMO would refuse (also surrounding blanks, as SUMO does).
    """
    if text != text.strip() or not text:
        raise ValueError(text)
    parts = text.split(":")
    if len(parts) == 1:
        seconds = float(text)
    elif len(parts) in (3, 4):
        numbers = [float(part) for part in parts]
        if any(not math.isfinite(x) for x in numbers):
            raise ValueError(text)
        days = numbers[0] if len(parts) == 4 else 0.0
        hours, minutes, secs = numbers[-3:]
        seconds = ((days * 24 + hours) * 60 + minutes) * 60 + secs
    else:
        raise ValueError(text)
    if not math.isfinite(seconds):
        raise ValueError(text)
    return seconds


def split_file_list(text: str) -> list[str]:
    """SUMO's file list: comma-separated names, each trimmed and %-decoded (``"a.xml, b%20c.xml"``).

    Raises ``ValueError`` for an empty entry (``"a.xml,,b.xml"``, a trailing comma).
    """
    names = [unquote(part.strip()) for part in text.split(",")]
    if any(not name for name in names):
        raise ValueError(text)
    return names


def _substitute(value: str) -> str:
    def replace(match: re.Match[str]) -> str:
        name = match.group(1)
        if name in _SPECIAL_ENV:
            return match.group(0)
        return os.environ.get(name, "")

    return _ENV.sub(replace, value)


def _problem_env(raw: str) -> str:
    unset = [name for name in _ENV.findall(raw) if name not in _SPECIAL_ENV and name not in os.environ]
    return f" (environment variable {', '.join(unset)} is not set)" if unset else ""


def read_sumocfg(
    path: str | os.PathLike[str],
    *,
    shown: str | os.PathLike[str] | None = None,
    require_net_file: bool = True,
) -> SumoConfig:
    """Read a SUMO configuration file (see the module docstring for the rules).

    ``shown`` is how messages name the file (default: ``path`` as given). The network, route and
    additional files it names must exist. ``require_net_file=False`` accepts a configuration
    without ``net-file`` (the caller names the network otherwise). Raises
    :class:`~sumo_pcbf.errors.ScenarioError` (file: the configuration, key: the SUMO option).
    """
    given = Path(path)
    name = Path(shown) if shown is not None else given

    def fail(option: str | None, problem: str) -> ScenarioError:
        return ScenarioError(name, option, problem)

    try:
        resolved = given.expanduser().resolve()
        with resolved.open("rb") as stream:
            root = ET.parse(stream).getroot()
    except FileNotFoundError:
        raise fail(None, "SUMO configuration file not found") from None
    except IsADirectoryError:
        raise fail(None, "is a folder, not a SUMO configuration file") from None
    except ET.ParseError as error:
        raise fail(None, f"not a SUMO configuration: not well-formed XML ({error})") from None
    except (OSError, ValueError, RuntimeError) as error:
        raise fail(
            None, f"cannot read the SUMO configuration: {getattr(error, 'strerror', None) or error}"
        ) from None
    if root.tag not in CONFIG_ROOTS:
        what = _OTHER_ROOTS.get(root.tag)
        expected = " or ".join(f"<{tag}>" for tag in CONFIG_ROOTS)
        raise fail(
            None,
            f"not a SUMO configuration: root element <{root.tag}>"
            + (f" ({what})" if what else "")
            + f", expected {expected}",
        )
    folder = resolved.parent

    options: dict[str, str] = {}
    written: dict[str, str] = {}  # option -> its value as written (messages)
    for element in root.iter():
        if element is root:
            continue
        for attribute in ("value", "v"):
            raw = element.get(attribute)
            if raw is None:
                continue
            option = OPTION_SYNONYMS.get(element.tag, element.tag)
            if not raw:
                continue  # SUMO leaves an option with an empty value unset
            value = _substitute(raw)
            if not value:  # SUMO substitutes after that test and then fails on the empty value
                raise fail(option, f"{raw!r} is empty{_problem_env(raw)}")
            if option in options:
                raise fail(option, f"set twice ({written[option]!r} and {raw!r}); SUMO refuses that")
            options[option] = value
            written[option] = raw

    def files(option: str) -> tuple[Path, ...]:
        if option not in options:
            return ()
        try:
            names = split_file_list(options[option])
        except ValueError:
            raise fail(
                option, f"empty file name in {written[option]!r} (files are separated by commas)"
            ) from None
        found: list[Path] = []
        for entry in names:
            candidate = Path(entry)
            resolved_file = (candidate if candidate.is_absolute() else folder / candidate).resolve()
            if not resolved_file.is_file():
                what = "is a folder, not a file" if resolved_file.is_dir() else "file not found"
                hint = ""
                if " " in entry and all((folder / part).is_file() for part in entry.split()):
                    hint = " (SUMO separates files with commas, not spaces)"
                raise fail(option, f"{what}: {_show(resolved_file)}{hint}{_problem_env(written[option])}")
            found.append(resolved_file)
        return tuple(found)

    def time(option: str) -> float | None:
        if option not in options:
            return None
        try:
            return parse_time(options[option])
        except ValueError:
            raise fail(
                option,
                f"expected a time in seconds or D:H:M:S, got {options[option]!r}"
                f"{_problem_env(written[option])}",
            ) from None

    net_files = files("net-file")
    if len(net_files) > 1:
        raise fail("net-file", f"names {len(net_files)} networks; SUMO loads one")
    if not net_files and require_net_file:
        raise fail(
            "net-file",
            'required option missing: the configuration names no network (<net-file value="..."/>)',
        )
    seed = None
    if "seed" in options:
        try:
            seed = int(options["seed"])
        except ValueError:
            raise fail("seed", f"expected an integer, got {options['seed']!r}") from None
    end = time("end")
    return SumoConfig(
        path=resolved,
        net_file=net_files[0] if net_files else None,
        route_files=files("route-files"),
        additional_files=files("additional-files"),
        step_length_s=time("step-length"),
        begin_s=time("begin"),
        end_s=None if end is None or end < 0 else end,
        time_to_teleport_s=time("time-to-teleport"),
        seed=seed,
        options=options,
    )
