"""A text progress bar on stderr that appears only when a run takes more than a moment."""

from __future__ import annotations

import sys
import time


class ProgressBar:
    """Call with a fraction in [0, 1]; draws after ``delay_s`` and finishes with a newline."""

    def __init__(self, label: str, *, delay_s: float = 0.7, width: int = 30, stream=None):
        self.label, self.delay_s, self.width = label, delay_s, width
        self.stream = stream or sys.stderr
        self.t0 = time.perf_counter()
        self.shown = False

    def __call__(self, fraction: float) -> None:
        elapsed = time.perf_counter() - self.t0
        if not self.shown and elapsed < self.delay_s and fraction < 1.0:
            return
        if fraction >= 1.0 and not self.shown:
            return
        self.shown = True
        n = int(round(self.width * min(max(fraction, 0.0), 1.0)))
        eta = elapsed / fraction - elapsed if fraction > 0 else float("nan")
        self.stream.write(f"\r{self.label} [{'#' * n}{'.' * (self.width - n)}] {100 * fraction:5.1f} %  {elapsed:5.1f} s  (left {eta:4.1f} s)")
        if fraction >= 1.0:
            self.stream.write("\n")
        self.stream.flush()
