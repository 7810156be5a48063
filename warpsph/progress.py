"""Progress of a run on stderr: a one-line bar on a terminal, a line every ~10 % elsewhere.

The bar shows the simulated time [s], the step rate and the estimated time left. Where stderr is
not a terminal, or the ``CI`` environment variable is set, nothing is redrawn: a plain line is
written each time another tenth of the run is done, so CI logs stay short. While the bar is
shown, :meth:`Progress.redirect_logging` lets ``logging`` output pass above it without tearing
the line.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import shutil
import sys
import time as _time
from typing import TextIO

__all__ = ["Progress", "progress_mode"]

_CLEAR = "\r\x1b[K"


def progress_mode(stream: TextIO | None = None, *, enabled: bool = True) -> str:
    """``"bar"`` on an interactive terminal, ``"log"`` in CI or when redirected, ``"off"`` if disabled."""
    if not enabled:
        return "off"
    stream = sys.stderr if stream is None else stream
    if os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no"):
        return "log"
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError):
        tty = False
    return "bar" if tty else "log"


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class _BarSafeStream:
    """Stream wrapper for logging handlers: clears the bar, writes, redraws it."""

    def __init__(self, progress: "Progress", stream: TextIO):
        self._progress = progress
        self._stream = stream

    def write(self, s: str) -> int:
        self._progress._clear()
        n = self._stream.write(s)
        if s.endswith("\n"):
            self._progress._draw()
        return n

    def flush(self):
        self._stream.flush()

    def __getattr__(self, name):
        return getattr(self._stream, name)


class Progress:
    """Tracks one run from ``start`` to ``total`` in simulated time [s] or in steps.

    Args:
        total: Value at which the run is complete (t_end [s] or the final step count).
        start: Value at the start of this invocation (the time or step of a resumed run).
        by_steps: Whether ``total`` counts steps (else simulated time).
        label: Shown before the bar (the scene name).
        stream: Where to write (default stderr).
        mode: ``"bar"``, ``"log"`` or ``"off"``; default :func:`progress_mode` of ``stream``.
    """

    def __init__(
        self,
        total: float,
        *,
        start: float = 0.0,
        by_steps: bool = False,
        label: str = "",
        stream: TextIO | None = None,
        mode: str | None = None,
    ):
        self.stream = sys.stderr if stream is None else stream
        self.mode = progress_mode(self.stream) if mode is None else mode
        if self.mode not in ("bar", "log", "off"):
            raise ValueError(f"mode = {mode!r}; it must be 'bar', 'log' or 'off'")
        self.total = float(total)
        self.start = float(start)
        self.by_steps = by_steps
        self.label = label
        self._t0 = _time.perf_counter()
        self._step0: int | None = None
        self._step = 0
        self._sim_time = 0.0
        self._fraction = 0.0
        self._next_log = 0.1
        self._shown = False
        self._closed = False

    @property
    def fraction(self) -> float:
        """Share of the run done, in [0, 1]."""
        return self._fraction

    def update(self, *, time: float, step: int):
        """Record the simulated time t [s] and step count reached."""
        if self._step0 is None:
            self._step0 = int(step)
        self._sim_time = float(time)
        self._step = int(step)
        value = float(step) if self.by_steps else float(time)
        span = self.total - self.start
        f = 1.0 if span <= 0.0 else (value - self.start) / span
        self._fraction = min(max(f, 0.0), 1.0)
        if self.mode == "bar":
            self._draw()
        elif self.mode == "log":
            while self._fraction >= self._next_log - 1e-12 and self._next_log <= 1.0 + 1e-12:
                self.stream.write(self._line() + "\n")
                self.stream.flush()
                self._next_log += 0.1

    def close(self):
        """End the bar's line (a finished bar stays on screen)."""
        if self._closed:
            return
        self._closed = True
        if self.mode == "bar" and self._shown:
            self.stream.write("\n")
            self.stream.flush()

    @contextlib.contextmanager
    def redirect_logging(self, *loggers: logging.Logger):
        """Route the stream handlers of ``loggers`` (default: root and ``warpsph``) around the bar."""
        if self.mode != "bar":
            yield
            return
        loggers = loggers or (logging.getLogger(), logging.getLogger("warpsph"))
        swapped = []
        for lg in loggers:
            for h in lg.handlers:
                if isinstance(h, logging.StreamHandler) and not isinstance(h, logging.FileHandler):
                    if getattr(h, "stream", None) in (self.stream, sys.stderr, sys.stdout):
                        swapped.append((h, h.setStream(_BarSafeStream(self, h.stream))))
        try:
            yield
        finally:
            for h, old in swapped:
                h.setStream(old)

    # -- drawing ------------------------------------------------------------------------------

    def _rates(self) -> tuple[float, float, float]:
        elapsed = _time.perf_counter() - self._t0
        steps = self._step - (self._step0 or 0)
        rate = steps / elapsed if elapsed > 0 else 0.0
        f = self._fraction
        eta = elapsed * (1.0 - f) / f if f > 0 else math.inf
        return elapsed, rate, eta

    def _line(self) -> str:
        elapsed, rate, eta = self._rates()
        if self.by_steps:
            what = f"step {self._step:,}/{int(self.total):,}  t = {self._sim_time:.4g} s"
        else:
            what = f"t = {self._sim_time:.4g}/{self.total:.4g} s  step {self._step:,}"
        return (
            f"{self.label + ': ' if self.label else ''}{100 * self._fraction:5.1f}%  {what}  "
            f"{rate:,.0f} steps/s  elapsed {_duration(elapsed)}  ETA {_duration(eta)}"
        )

    def _draw(self):
        if self.mode != "bar" or self._closed:
            return
        text = self._line()
        width = shutil.get_terminal_size((100, 20)).columns
        room = max(width - len(text) - 4, 0)
        bar = ""
        if room >= 10:
            n = min(room, 40)
            full = int(round(self._fraction * n))
            bar = "[" + "#" * full + "." * (n - full) + "] "
        self.stream.write(_CLEAR + (bar + text)[: max(width - 1, 1)])
        self.stream.flush()
        self._shown = True

    def _clear(self):
        if self.mode == "bar" and self._shown and not self._closed:
            self.stream.write(_CLEAR)
