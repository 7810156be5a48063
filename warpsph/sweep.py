"""Scene options from the command line, and parameter sweeps over them.

``warpsph run SCENE.py --set NAME=VALUE --sweep NAME=V1,V2,...`` (and a scene script's own command
line) pass options to the scene's ``build(resolution, **options)``. A scene script that defines
``DEFAULTS`` (every script in ``scenes/`` does) has its options checked before anything runs: an
unknown name, or a value that is not of its default's kind, is a ValueError naming it, and each
value is converted to that kind (``--set film_layers=2`` gives the int 2, ``--set inclination=30``
the float 30.0). ``resolution`` is ``build``'s own argument and may be swept too (a convergence
study). :func:`plan_runs` expands the sweeps into one options dict per run (every combination, the
first ``--sweep`` varying slowest) and :func:`folder_name` names each run's output folder.
"""

from __future__ import annotations

import itertools
import json
import math
import re
from pathlib import Path
from typing import Any, Callable, Sequence

__all__ = ["RESOLUTION", "describe_options", "folder_name", "parse_set", "parse_sweep", "plan_runs", "scene_defaults"]

RESOLUTION = "resolution"  # build()'s own argument, sweepable like an option
_NO_DEFAULT = object()


def parse_set(text: str) -> tuple[str, str]:
    """``NAME=VALUE`` of ``--set`` as (name, the value's text); ValueError names a malformed one."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip().isidentifier() or not value.strip():
        raise ValueError(f"--set {text!r}: give NAME=VALUE with an option name, e.g. --set inclination=30")
    return name.strip(), value.strip()


def split_values(text: str) -> list[str]:
    """The comma-separated values of a ``--sweep``, split only at commas outside brackets
    (``[64,32],[128,64]`` is two values)."""
    items, depth, start = [], 0, 0
    for k, c in enumerate(text):
        if c in "[(":
            depth += 1
        elif c in "])":
            depth -= 1
        elif c == "," and depth == 0:
            items.append(text[start:k])
            start = k + 1
    items.append(text[start:])
    return [v.strip() for v in items if v.strip()]


def parse_sweep(text: str) -> tuple[str, list[str]]:
    """``NAME=V1,V2,...`` of ``--sweep`` as (name, the values' texts); ValueError names a malformed one."""
    name, sep, values = text.partition("=")
    items = split_values(values)
    if not sep or not name.strip().isidentifier() or not items:
        raise ValueError(f"--sweep {text!r}: give NAME=V1,V2,... with an option name, e.g. --sweep inclination=20,35,50")
    return name.strip(), items


def _number(text: str) -> float | None:
    try:
        v = float(text.replace("_", ""))
    except ValueError:
        return None
    return v


def option_value(text: str) -> Any:
    """A value with no default to go by: true/false, none/null, a number (int where it is written as one), a
    JSON list or object, else the text itself. A number that is not finite is a ValueError."""
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    if t.lower() in ("none", "null"):
        return None
    if t[:1] in "[{":
        try:
            return json.loads(t)
        except ValueError:
            pass
    if re.fullmatch(r"[+-]?\d[\d_]*", t):
        return int(t.replace("_", ""))
    v = _number(t)
    if v is not None:
        if not math.isfinite(v):
            raise ValueError(f"{text!r} is not a finite number")
        return v
    return t


def convert(name: str, text: str, default: Any = _NO_DEFAULT) -> Any:
    """The value of option ``name`` from its text, of its default's kind: true/false for a bool, a whole number
    for an int, a finite number for a float, the text for a string, anything :func:`option_value` reads
    otherwise. ValueError names the option, its default and the text."""
    def fail(kind: str):
        raise ValueError(f"scene option {name} takes {kind} (default {default!r}), not {text!r}")

    if default is _NO_DEFAULT or default is None or not isinstance(default, (bool, int, float, str)):
        return option_value(text)
    t = text.strip()
    if isinstance(default, bool):
        if t.lower() in ("true", "yes", "1"):
            return True
        if t.lower() in ("false", "no", "0"):
            return False
        fail("true or false")
    if isinstance(default, str):
        return t
    v = _number(t)
    if v is None or not math.isfinite(v):
        fail("a finite number")
    if isinstance(default, int):
        if v != int(v):
            fail("a whole number")
        return int(v)
    return v


def scene_defaults(build: Callable) -> dict | None:
    """The ``DEFAULTS`` dict of the module that defines ``build`` (a scene script's options), if it has one."""
    d = getattr(build, "__globals__", {}).get("DEFAULTS")
    return dict(d) if isinstance(d, dict) else None


def describe_options(build: Callable) -> list[str]:
    """``name = default  # comment`` per option of the scene (the comment from the ``DEFAULTS`` line of the
    script's source, where it has one: units, meaning), and ``resolution``."""
    defaults = scene_defaults(build)
    if defaults is None:
        return ["this scene script defines no DEFAULTS: see its build() for the options it takes"]
    notes: dict[str, str] = {}
    source = getattr(build, "__globals__", {}).get("__file__")
    if source and Path(source).is_file():
        for line in Path(source).read_text().splitlines():
            m = re.match(r"""\s*["'](\w+)["']\s*:.*#\s*(.+)$""", line)
            if m and m.group(1) in defaults:
                notes.setdefault(m.group(1), m.group(2).strip())
    lines = [f"{name} = {value!r}" + (f"  # {notes[name]}" if name in notes else "") for name, value in defaults.items()]
    return lines + [f"{RESOLUTION} = 1.0  # build()'s resolution factor (--resolution; dx = dx / resolution)"]


def plan_runs(sets: Sequence[tuple[str, str]], sweeps: Sequence[tuple[str, Sequence[str]]], defaults: dict | None,
              resolution: float) -> list[dict]:
    """One dict of options per run: the ``--set`` options, and every combination of the ``--sweep`` values (the
    first sweep varying slowest). ``resolution`` (build's argument) is in every dict. Everything is checked before
    any run: a name given twice, an unknown name (where ``defaults`` is known), a value of the wrong kind, a value
    repeated within a sweep, and two runs that would share an output folder are ValueErrors."""
    names = [n for n, _ in sets] + [n for n, _ in sweeps]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"option(s) {twice} given more than once (in --set and --sweep, or twice)")
    if defaults is not None:
        unknown = sorted(set(names) - set(defaults) - {RESOLUTION})
        if unknown:
            raise ValueError(f"unknown scene option(s) {unknown}; the scene's options and defaults: {defaults}")
    kinds = {**(defaults or {}), RESOLUTION: 1.0}

    def value(name: str, text: str):
        v = convert(name, text, kinds.get(name, _NO_DEFAULT))
        if name == RESOLUTION and not (isinstance(v, float) and v > 0):
            raise ValueError(f"{RESOLUTION} must be a positive number, not {text!r}")
        return v

    fixed = {RESOLUTION: float(resolution), **{n: value(n, t) for n, t in sets}}
    axes = []
    for name, texts in sweeps:
        values = [value(name, t) for t in texts]
        repeated = [v for k, v in enumerate(values) if v in values[:k]]
        if repeated:
            raise ValueError(f"--sweep {name}: value {repeated[0]!r} is given twice")
        axes.append([(name, v) for v in values])
    runs = [{**fixed, **dict(combo)} for combo in itertools.product(*axes)]
    swept = [n for n, _ in sweeps]
    folders = [folder_name(r, swept) for r in runs]
    clash = sorted({f for f in folders if folders.count(f) > 1})
    if clash:
        raise ValueError(f"runs of the sweep would share the output folder(s) {clash}; give values that differ "
                         "in their text")
    return runs


def _text(v: Any) -> str:
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def safe_name(text: str, fallback: str) -> str:
    """``text`` as a file or folder name: runs of characters other than letters, digits and ``._-`` become
    ``_``, leading and trailing ``._`` go; ``fallback`` if nothing is left."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(text)).strip("._") or fallback


def folder_name(run: dict, swept: Sequence[str]) -> str:
    """``NAME-VALUE_NAME2-VALUE2`` of the swept options of ``run`` (floats in full, so close values get
    different folders), made a :func:`safe_name`."""
    return safe_name("_".join(f"{name}-{_text(run[name])}" for name in swept), "run")
