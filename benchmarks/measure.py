"""Measuring helpers: median wall time, peak memory, compile times, compile counting."""

from __future__ import annotations

import contextlib
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass


def _status_kb(field: str) -> int | None:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def reset_peak_rss() -> bool:
    """Reset the kernel's peak-RSS mark (VmHWM) of this process; False if unsupported."""
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        return True
    except OSError:
        return False


@dataclass
class Timed:
    """Median and all wall times of repeated calls, the last result, peak memory."""

    median_s: float
    times_s: list[float]
    result: object
    peak_rss_mb: float | None  # process peak resident set during the calls (VmHWM)
    rss_growth_mb: float | None  # peak minus resident set before the calls


def timed(fn: Callable[[], object], repeats: int) -> Timed:
    """Call ``fn`` ``repeats`` times; median wall time; peak RSS while it ran.

    Peak memory is the whole process's VmHWM (reset before the calls via
    /proc/self/clear_refs), so it includes CasADi/SUNDIALS C++ allocations that
    tracemalloc would not see, and everything already resident (Python, NumPy,
    the model); ``rss_growth_mb`` is the part added by the calls.
    """
    before = _status_kb("VmRSS")
    ok = reset_peak_rss()
    times, result = [], None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    peak = _status_kb("VmHWM") if ok else None
    return Timed(
        statistics.median(times), times, result,
        peak / 1024 if peak else None,
        (peak - before) / 1024 if (peak and before) else None,
    )


@contextlib.contextmanager
def temporary_cache():
    """Point $CRANE_SIM_CACHE at a fresh empty directory for the duration (cold compiles)."""
    old = os.environ.get("CRANE_SIM_CACHE")
    with tempfile.TemporaryDirectory(prefix="crane-sim-bench-cache-") as d:
        os.environ["CRANE_SIM_CACHE"] = d
        try:
            yield d
        finally:
            if old is None:
                os.environ.pop("CRANE_SIM_CACHE", None)
            else:
                os.environ["CRANE_SIM_CACHE"] = old


class CompileCounter:
    """Counts C compilations (cache misses of codegen.build.build) and compile_system calls.

    Wraps ``codegen.model.build`` and ``crane_model.run.compile_system`` /
    ``codegen.model.compile_system`` while active.
    """

    def __init__(self) -> None:
        self.compiles = 0
        self.cache_hits = 0
        self.compile_system_calls = 0

    def __enter__(self) -> CompileCounter:
        import codegen.model as cm
        import crane_model.run as cr

        self._cm, self._cr = cm, cr
        self._build, self._cs_model, self._cs_run = cm.build, cm.compile_system, cr.compile_system

        def build(src):
            lib = self._build(src)
            if lib.from_cache:
                self.cache_hits += 1
            else:
                self.compiles += 1
            return lib

        def compile_system(*a, **k):
            self.compile_system_calls += 1
            return self._cs_model(*a, **k)

        cm.build = build
        cm.compile_system = compile_system
        cr.compile_system = compile_system
        return self

    def __exit__(self, *exc) -> None:
        self._cm.build = self._build
        self._cm.compile_system = self._cs_model
        self._cr.compile_system = self._cs_run


def compile_times(system) -> dict:
    """Cold (empty temporary cache: generate + compile + load) and warm (cache hit) compile_system times."""
    from codegen.model import compile_system

    with temporary_cache():
        t0 = time.perf_counter()
        cold = compile_system(system)
        cold_s = time.perf_counter() - t0
        warm_times = []
        for _ in range(3):
            t0 = time.perf_counter()
            warm = compile_system(system)
            warm_times.append(time.perf_counter() - t0)
    return {
        "compile_cold_s": cold_s,
        "compile_cold_generate_s": cold.generate_s,
        "compile_cold_cc_s": cold.compile_s,
        "compile_warm_s": statistics.median(warm_times),
        "warm_from_cache": bool(warm.from_cache),
    }


def progress_log() -> Callable[[str], None]:
    """A logger printing "[elapsed s] message" to stderr, elapsed from this call (the benchmark scripts' progress)."""
    t_start = time.perf_counter()

    def log(msg: str) -> None:
        print(f"[{time.perf_counter() - t_start:7.1f} s] {msg}", file=sys.stderr, flush=True)

    return log
