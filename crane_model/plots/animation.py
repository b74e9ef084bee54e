"""The crane movie (report 5.4.3, Figure 5.16): the pitch-plane vehicle moving over a time window, axle forces beside it.

Left: a side view in the vehicle's frame (distance behind the front axle).
The carrier and the dolly (or truck and trailer) are drawn as lines
through their connection points, the boom as its deflected shape from the
modal coordinates (phi @ eta at every node), the wheels on the road under
each tire, the suspensions as links from the wheels to the bodies, the road
profile passing underneath. Vertical motion (the change from the state at
rest at t = 0) is exaggerated by ``scale`` and drawn about schematic base
heights: the model is vertical and pitch only, it has no heights.

Right: the tire force of every axle at that instant (bars, kN) with its
static load (black ticks).

Frames are ``frame_dt`` apart (0.025 s as in the report) and play at
``fps`` frames per second (default real time, 1 / frame_dt: each frame
lasts frame_dt * 1000 ms). GIF is written with Pillow, its delays rounded to
the format's 10 ms steps so that the running time stays real
(:func:`gif_delays_ms`); MP4 with ffmpeg (system package ``ffmpeg``).

Window checks (the report's three movie problems): the window must start
after the last axle has met the road (road start + its delay
``x_last / speed``) and must end within the simulated time.
"""

from __future__ import annotations

import os
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from ..core.errors import InputError
from .common import KN, colours, pyplot

BASE_HEIGHT_M = {"body": 1.6, "boom": 3.0}
WHEEL_RADIUS_M = 0.5


@dataclass(frozen=True)
class Frame:
    """Everything drawn at one instant: body lines (x_m, height_m), wheels (x, centre height), forces (N)."""

    t: float
    bodies: dict[str, tuple[np.ndarray, np.ndarray]]
    wheels: tuple[np.ndarray, np.ndarray]
    road: tuple[np.ndarray, np.ndarray]
    forces_N: np.ndarray


def window_limits(vehicle, speed_m_s: float, road_start_s: float) -> tuple[float, int, float]:
    """(earliest movie start s, index of the last axle, its delay s)."""
    xs = [a.x_m for a in vehicle.axles]
    last = vehicle.axles[int(np.argmax(xs))]
    delay = last.x_m / speed_m_s
    return road_start_s + delay, last.index, delay


def check_window_values(vehicle, *, speed_m_s: float, road_start_s: float, t_end_s: float, start: float, length: float) -> tuple[float, float]:
    """(start, end) of a movie window, or InputError saying which limit it breaks (before or after a run)."""
    if not (np.isfinite(start) and np.isfinite(length) and length > 0):
        raise InputError("--length", length, "a finite window length > 0 s")
    earliest, last, delay = window_limits(vehicle, speed_m_s, road_start_s)
    if start < earliest - 1e-9:
        x_last = max(a.x_m for a in vehicle.axles)
        raise InputError(
            "--start", start,
            f">= {earliest:.3f} s: the road starts at {road_start_s:g} s under the front axle and reaches axle "
            f"{last} ({x_last:.2f} m behind) {delay:.3f} s later",
        )
    if start + length > t_end_s + 1e-9:
        raise InputError("--length", length, f"<= {t_end_s - start:.3f} s: the run ends at {t_end_s:g} s (start {start:g} s)")
    return start, start + length


def check_window(res, vehicle, start: float, length: float) -> tuple[float, float]:
    """:func:`check_window_values` for a RunResult of ``vehicle``."""
    return check_window_values(
        vehicle, speed_m_s=res.speed_m_s, road_start_s=float(getattr(res.road, "start_time", 1.0)),
        t_end_s=float(res.simulation.t[-1]), start=start, length=length,
    )


class _Geometry:
    """Vertical displacements of the body points and boom nodes as functions of the state history."""

    def __init__(self, vehicle, p: np.ndarray):
        system = vehicle.system
        self.vehicle = vehicle
        self.lines: list[tuple[str, np.ndarray, ca.Function]] = []
        cfg = getattr(vehicle, "config", None)
        cg_given = getattr(vehicle, "body_cg_x", None) or {}
        params = {"carrier": getattr(cfg, "carrier_params", {}) or {}, "dolly": getattr(cfg, "dolly_params", {}) or {}}
        first_x: dict[str, float] = {}
        for a in vehicle.axles:
            first_x.setdefault(re.split(r"[_.]", a.name)[0], a.x_m)
        for comp in system.components:
            if comp.kind not in ("rigid_body", "sprung_mass") or not comp.points:
                continue
            if comp.name in cg_given:
                cg = float(cg_given[comp.name])
            elif comp.name in params and "cg" in params[comp.name] and comp.name in first_x:
                cg = first_x[comp.name] + float(params[comp.name]["cg"])
            else:
                continue
            xs = np.array([cg + pt.x_m for pt in comp.points])
            order = np.argsort(xs)
            expr = ca.vertcat(*[comp.points[k].position for k in order])
            f = ca.Function(f"{comp.name}_pos", [system.x, system.p], [expr])
            self.lines.append((comp.name, xs[order], f))
        self.p = p
        self.boom = None
        if getattr(vehicle, "modal", None) is not None:
            names = system.state_names
            idx = {}
            for i, n in enumerate(names):
                m = re.fullmatch(r"boom\.(?:eta|y)_(\d+)", n)
                if m:
                    idx[int(m.group(1))] = i
            modal = vehicle.modal
            if len(idx) == modal.n_modes:
                rows = np.array([modal.node_rows(n) for n in range(len(modal.boom.nodes_m))])
                self.boom = (vehicle.boom_x0_m + np.asarray(modal.boom.nodes_m), rows, [idx[k + 1] for k in range(modal.n_modes)])

    def displacements(self, x: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """{body: (x_m, w_m)} for states ``x`` (nx, n_frames): w has shape (n_points, n_frames)."""
        out = {}
        for name, xs, f in self.lines:
            w = np.asarray(f.map(x.shape[1])(x, np.repeat(self.p[:, None], x.shape[1], axis=1)))
            out[name] = (xs, w)
        if self.boom is not None:
            xs, rows, ix = self.boom
            out["boom"] = (xs, rows @ x[ix, :])
        elif getattr(self.vehicle, "modal", None) is not None and hasattr(self.vehicle, "boom_node_displacements"):
            xs = self.vehicle.boom_x0_m + np.asarray(self.vehicle.modal.boom.nodes_m)
            out["boom"] = (xs, np.asarray(self.vehicle.boom_node_displacements(x)).reshape(len(xs), -1))
        return out


def movie_frames(res, vehicle, *, start: float, length: float, frame_dt: float = 0.025, scale: float = 20.0) -> list[Frame]:
    """The frames of the window [start, start + length] (checked), every ``frame_dt`` s."""
    from ..roads.base import tire_elevations

    t0, t1 = check_window(res, vehicle, start, length)
    sim = res.simulation
    times = np.arange(t0, t1 + 1e-9, frame_dt)
    k = np.clip(np.searchsorted(sim.t, times - 1e-9), 0, sim.t.size - 1)
    geo = _Geometry(vehicle, np.asarray(sim.p, dtype=float))
    disp = geo.displacements(np.asarray(sim.x)[:, k])
    rest = geo.displacements(np.asarray(sim.x)[:, :1])
    ax_x = np.array([a.x_m for a in vehicle.axles])
    wheel_road = tire_elevations(res.road, sim.t[k], ax_x / res.speed_m_s)
    x_max = max([ax_x.max()] + [float(xs.max()) for xs, _ in disp.values()])
    xs_road = np.linspace(-4.0, x_max + 2.0, 240)
    road_grid = tire_elevations(res.road, sim.t[k], np.clip(xs_road, 0, None) / res.speed_m_s)
    frames = []
    for j, tj in enumerate(sim.t[k]):
        bodies = {}
        for name, (xs, w) in disp.items():
            base = BASE_HEIGHT_M["boom" if name == "boom" else "body"]
            bodies[name] = (xs, base + scale * (w[:, j] - rest[name][1][:, 0]))
        wheels = (ax_x, WHEEL_RADIUS_M + scale * wheel_road[:, j])
        frames.append(Frame(float(tj), bodies, wheels, (xs_road, scale * road_grid[:, j]), np.asarray(sim.tire_forces[:, k[j]])))
    return frames


class _Scene:
    """The artists of the movie, created once and updated per frame (fast)."""

    def __init__(self, fig, frames: list[Frame], vehicle, *, static_N: np.ndarray, force_max_kN: float, scale: float):
        from matplotlib.patches import Circle

        self.vehicle = vehicle
        gs = fig.add_gridspec(1, 2, width_ratios=[2.6, 1.0])
        ax = self.ax = fig.add_subplot(gs[0, 0])
        axf = self.axf = fig.add_subplot(gs[0, 1])
        f0 = frames[0]
        rx, rz = f0.road
        lo = min(float(np.min(f.road[1])) for f in frames) - 0.6
        self.road_line, = ax.plot(rx, rz, color="0.3", lw=1.0, label="road")
        self.lo = lo
        self.road_fill = None
        cs = {"carrier": "C0", "dolly": "C2", "boom": "C3"}
        self.body_lines = {
            name: ax.plot(xs, z, "-" if name == "boom" else "o-", color=cs.get(name, "C4"), lw=2 if name == "boom" else 3, label=name)[0]
            for name, (xs, z) in f0.bodies.items()
        }
        self.pins = []
        if "boom" in f0.bodies and getattr(vehicle, "boom_points", None) and getattr(vehicle, "modal", None) is not None:
            nodes = vehicle.modal.boom.nodes_m
            self.pins = [vehicle.boom_x0_m + float(nodes[n]) for n in vehicle.boom_points.values()]
        self.pin_lines = [ax.plot([x, x], [0, 0], color="C3", lw=1.5)[0] for x in self.pins]
        self.wheels = [Circle((x, z), WHEEL_RADIUS_M, fc="0.2", ec="k", alpha=0.8) for x, z in zip(*f0.wheels)]
        for c in self.wheels:
            ax.add_patch(c)
        self.links = [ax.plot([x, x], [z, z], color="0.4", lw=1.2)[0] for x, z in zip(*f0.wheels)]
        ax.set_xlim(rx.min(), rx.max())
        ax.set_ylim(-1.2, 4.2)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("distance behind the front axle (m)")
        ax.set_ylabel(f"height (m, schematic; motion x{scale:g})")
        self.title = ax.set_title("", fontsize=10)
        ax.legend(loc="upper right", fontsize=7, ncol=4)
        n = len(f0.forces_N)
        self.bars = axf.bar(np.arange(1, n + 1), f0.forces_N / KN, color=colours(n))
        axf.scatter(np.arange(1, n + 1), static_N / KN, marker="_", s=300, color="k", label="static", zorder=3)
        axf.set_ylim(0, force_max_kN)
        axf.set_xticks(np.arange(1, n + 1))
        axf.set_xlabel("axle")
        axf.set_ylabel("tire force (kN)")
        axf.legend(fontsize=7, loc="upper right")
        axf.set_title("axle forces", fontsize=10)
        fig.tight_layout()

    def update(self, frame: Frame):
        rx, rz = frame.road
        self.road_line.set_data(rx, rz)
        if self.road_fill is not None:
            self.road_fill.remove()
        self.road_fill = self.ax.fill_between(rx, rz, self.lo, color="0.85", zorder=0)
        bodies = []
        for name, (xs, z) in frame.bodies.items():
            self.body_lines[name].set_data(xs, z)
            if name != "boom":
                bodies.append((xs, z))
        for x, line in zip(self.pins, self.pin_lines):
            top = float(np.interp(x, *frame.bodies["boom"]))
            below = [float(np.interp(x, xs, z)) for xs, z in bodies if xs.min() - 0.1 <= x <= xs.max() + 0.1]
            line.set_data([x, x], [below[0] if below else top, top])
        for (x, z), c, link in zip(zip(*frame.wheels), self.wheels, self.links):
            c.center = (x, z)
            near = [(abs(x - np.clip(x, xs.min(), xs.max())), xs, zz) for xs, zz in bodies]
            if near:
                _, xs, zz = min(near, key=lambda e: e[0])
                link.set_data([x, x], [z, float(np.interp(x, xs, zz))])
        for b, f in zip(self.bars, frame.forces_N):
            b.set_height(f / KN)
        self.title.set_text(f"{self.vehicle.name}   t = {frame.t:6.3f} s")
        return self


def draw_frame(fig, frame: Frame, vehicle, *, static_N: np.ndarray, force_max_kN: float, scale: float):
    """Draw one frame into ``fig``: side view (returned first) and axle-force bars (second)."""
    scene = _Scene(fig, [frame], vehicle, static_N=static_N, force_max_kN=force_max_kN, scale=scale).update(frame)
    return scene.ax, scene.axf


def gif_delays_ms(n_frames: int, frame_ms: float) -> list[int]:
    """Per-frame GIF delays, ms, for frames ``frame_ms`` apart.

    GIF stores delays in hundredths of a second, so 25 ms cannot be written
    as such (Pillow truncates it to 20 ms: the movie ran 25 % fast). The
    delays here are multiples of 10 ms (20, 30, 20, 30, ... for 25 ms) whose
    running sum stays within 5 ms of ``k * frame_ms``: the movie keeps real
    time over any stretch. No delay is below 10 ms.
    """
    edges = np.round(np.arange(n_frames + 1) * frame_ms / 10.0) * 10.0
    return [max(10, int(d)) for d in np.diff(edges)]


def _write_gif(fig, scene, frames: list[Frame], path: Path, *, frame_ms: float, dpi: float) -> None:
    """Render every frame with Agg and write an endless-loop GIF with Pillow, delays from :func:`gif_delays_ms`."""
    from PIL import Image

    fig.set_dpi(dpi)
    images = []
    for fr in frames:
        scene.update(fr)
        fig.canvas.draw()
        images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3]))
    delays = gif_delays_ms(len(images), frame_ms)
    if min(delays) < 20:
        import warnings

        warnings.warn(f"GIF frames {frame_ms:.3g} ms apart: many viewers show delays below 20 ms slower (lower --fps)", stacklevel=3)
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], duration=delays, loop=0)


def animate(res, vehicle, out: str | os.PathLike, *, start: float, length: float, frame_dt: float = 0.025,
            fps: float | None = None, scale: float = 20.0, dpi: int = 80) -> Path:
    """Write the movie of ``res`` (a RunResult of ``vehicle``) over [start, start + length] to ``out`` (.gif or .mp4).

    Args:
        fps: playback frames per second (default real time, 1 / frame_dt).
        scale: exaggeration of the vertical motion.
    """
    from matplotlib.animation import FFMpegWriter, FuncAnimation

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise InputError("--out", str(out), "a .gif or .mp4 file")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError("--out", str(out), "a .gif file: MP4 needs ffmpeg (system package ffmpeg), which is not installed")
    if not (np.isfinite(frame_dt) and frame_dt > 0):
        raise InputError("--frame-dt", frame_dt, "a time between frames > 0 s")
    if fps is not None and not (np.isfinite(fps) and fps > 0):
        raise InputError("--fps", fps, "playback frames per second > 0 (default real time, 1 / frame_dt)")
    frames = movie_frames(res, vehicle, start=start, length=length, frame_dt=frame_dt, scale=scale)
    static = np.asarray(res.simulation.equilibrium.tire_forces, dtype=float)
    fmax = 1.1 * max(float(np.max([f.forces_N.max() for f in frames])), float(static.max())) / KN
    plt = pyplot()
    fig = plt.figure(figsize=(11, 3.6))
    scene = _Scene(fig, frames, vehicle, static_N=static, force_max_kN=fmax, scale=scale)
    fps = fps or 1.0 / frame_dt
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.stem}.tmp{out.suffix}")
    try:
        if suffix == ".gif":
            _write_gif(fig, scene, frames, tmp, frame_ms=1000.0 / fps, dpi=dpi)
        else:
            anim = FuncAnimation(fig, lambda j: scene.update(frames[j]), frames=len(frames), blit=False)
            anim.save(str(tmp), writer=FFMpegWriter(fps=fps), dpi=dpi)
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
        plt.close(fig)
    return out
