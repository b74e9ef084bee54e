"""Runs started from the screens: one background worker, progress polled by the page.

A job writes the configuration the screens produced as ``RUNS/.unsaved/<job>.toml`` and
runs it as ``crane-sim simulate RUNS/.unsaved/<job>.toml --out RUNS/.unsaved/<job>``
does (:mod:`crane_model.ui.engine`), with a progress callback instead of the terminal
bar. Jobs run one at a time (later ones wait); a failing job keeps the reason
(the CLI's one-line message) and leaves no run directory behind.
"""

from __future__ import annotations

import logging
import threading
import time
import traceback
import uuid
from dataclasses import dataclass, field

from ..core.errors import CraneSimError
from ..results.files import atomic_write_text
from . import engine
from .runs_folder import UNSAVED, RunsFolder

log = logging.getLogger(__name__)


@dataclass
class Job:
    """One run: ``state`` is queued, running, done or failed; ``fraction`` of the simulated time reached (0..1)."""

    id: str
    name: str
    state: str = "queued"
    phase: str = "waiting for the previous run"
    fraction: float = 0.0
    error: str | None = None
    run: str | None = None
    started: float = field(default_factory=time.time)
    wall_s: float | None = None

    def as_dict(self) -> dict:
        return {"id": self.id, "name": self.name, "state": self.state, "phase": self.phase, "fraction": self.fraction,
                "error": self.error, "run": self.run, "wall_s": self.wall_s}


class Jobs:
    """The jobs of one application; thread-safe, shared by every browser tab."""

    def __init__(self, folder: RunsFolder):
        self.folder = folder
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        self._one_run = threading.Lock()

    def start(self, config_toml: str, name: str) -> Job:
        """Queue a run of the configuration text ``config_toml``; returns its job at once."""
        job = Job(uuid.uuid4().hex[:12], name)
        with self._lock:
            self._jobs[job.id] = job
        threading.Thread(target=self._work, args=(job, config_toml), name=f"crane-sim-ui-{job.id}", daemon=True).start()
        return job

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            return self._jobs.get(job_id)

    def all(self) -> list[Job]:
        with self._lock:
            return sorted(self._jobs.values(), key=lambda j: j.started)

    def _work(self, job: Job, config_toml: str) -> None:
        with self._one_run:
            t0 = time.perf_counter()
            try:
                self._run(job, config_toml)
                job.state, job.phase = "done", "done"  # fraction: the integrator's last report (1.0)
            except CraneSimError as exc:
                job.state, job.error = "failed", f"error: {exc}"
            except Exception as exc:  # noqa: BLE001 - any failure is reported on the page, with the traceback in the log
                log.error("run %s failed:\n%s", job.id, traceback.format_exc())
                job.state, job.error = "failed", f"{type(exc).__name__}: {exc}"
            job.wall_s = time.perf_counter() - t0

    def _run(self, job: Job, config_toml: str) -> None:
        folder = self.folder
        folder.inside(UNSAVED).mkdir(exist_ok=True)
        source = folder.inside(UNSAVED, f"{job.id}.toml")
        out = folder.inside(UNSAVED, job.id)
        atomic_write_text(source, config_toml, field="configuration")
        job.state, job.phase = "running", "building the vehicle"
        config, vehicle = engine.load_vehicle(str(source))
        config = engine.effective_config(config, vehicle)
        job.phase = "compiling and solving the static equilibrium"

        def progress(fraction: float) -> None:
            job.phase, job.fraction = "integrating", float(fraction)

        res = engine.simulate_vehicle(vehicle, config, overrides=config.parameters, progress=progress)
        job.phase = "writing the run directory"
        summary = engine.vehicle_summary(vehicle, res)
        engine.write_outputs(vehicle, config, res, str(out), summary)
        job.run = f"{UNSAVED}/{job.id}"
