"""Time histories of one run: road under the front axle, tire forces per axle, boom connection forces."""

from __future__ import annotations

from ..core.errors import InputError
from ..results.rundir import as_run
from .common import colours, finish, pyplot, subplots
from .common import units as _units


def road_plot(run, *, title: str | None = None, units: str = "si"):
    """Road elevation under the front axle (mm; in with ``units="us"``) against time (s); report Table 5.1 'Plot Road'."""
    e = _units(units).elevation
    run = as_run(run)
    if run.road is None:
        raise InputError("road", str(run.path or run.name), "a run with road.csv (road elevations under the tires)")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(10, 3.2))
    ax.plot(run.t, e(run.road[0]), lw=0.8, color="C0", label=f"{run.axles[0].label}")
    ax.axvline(run.start_time_s, color="0.6", ls=":", lw=1, label=f"road starts ({run.start_time_s:g} s)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"road elevation ({e.name})")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    return finish(fig, title or f"{run.name}: road under the front axle")


def force_plot(run, axles=None, *, title: str | None = None, units: str = "si"):
    """Tire force (kN; lbf with ``units="us"``) of each selected axle against time (s), one panel per axle with its static load."""
    f = _units(units).force
    run = as_run(run)
    idx = run.select(axles)
    fig, axs = subplots(len(idx), max_cols=1, row_height=2.0)
    cs = colours(run.n_axles)
    for ax, i in zip(axs, idx):
        a = run.axles[i]
        ax.plot(run.t, f(run.forces[i]), lw=0.7, color=cs[i], label=a.label)
        ax.axhline(f(a.static_N), color="k", ls="--", lw=0.8, label="static")
        ax.set_ylabel(f"tire force ({f.name})")
        ax.legend(loc="upper right", fontsize=8, ncol=2)
        ax.grid(alpha=0.3)
    axs[-1].set_xlabel("time (s)")
    return finish(fig, title or f"{run.name}: tire forces")


def connection_force_plot(run, *, title: str | None = None, units: str = "si"):
    """Boom connection (pin) forces (kN; lbf with ``units="us"``) against time (s), one line per connection."""
    u = _units(units).force
    run = as_run(run)
    if run.connection_forces is None or not len(run.connection_names):
        raise InputError("connection forces", str(run.path or run.name), "a run with a boom (connection_forces.csv)")
    plt = pyplot()
    n = len(run.connection_names)
    fig, axs = plt.subplots(n, 1, figsize=(10, 2.2 * n + 0.9), sharex=True, squeeze=False)
    cs = colours(n)
    for k, (ax, name) in enumerate(zip(axs[:, 0], run.connection_names)):
        f = run.connection_forces[k]
        ax.plot(run.t, u(f), lw=0.7, color=cs[k], label=name)
        mean = float(f[run.keep].mean())
        ax.axhline(u(mean), color="k", ls="--", lw=0.8, label=f"mean {u(mean):.1f} {u.name}")
        ax.set_ylabel(f"force ({u.name})")
        ax.legend(loc="upper right", fontsize=8, ncol=2)
        ax.grid(alpha=0.3)
    axs[-1, 0].set_xlabel("time (s)")
    return finish(fig, title or f"{run.name}: boom connection forces (up on the boom)")


__all__ = ["connection_force_plot", "force_plot", "road_plot"]
