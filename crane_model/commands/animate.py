"""``crane-sim animate PRESET_OR_FILE --start S --length L``: the crane movie (report 5.4.3), GIF or MP4.

The movie needs the full state history, which a run directory does not
keep, so the vehicle is simulated here (to ``--start + --length`` unless
``--duration`` is given) on the same road options as ``crane-sim simulate``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..core.errors import InputError


def command(args: argparse.Namespace) -> int:
    from ..api import load_vehicle, parse_set, simulate_vehicle
    from ..plots.animation import animate, check_window, check_window_values

    out = Path(args.out) if args.out else Path("movie.gif")
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise InputError("--out", str(out), "a .gif or .mp4 file")
    if not (args.length > 0):
        raise InputError("--length", args.length, "a window length > 0 s")
    config, vehicle = load_vehicle(args.target, args.joints)
    duration = args.duration if args.duration is not None else args.start + args.length
    speed = args.speed if args.speed is not None else config.speed_m_s
    if speed > 0:  # check the window before spending time on the run
        check_window_values(vehicle, speed_m_s=speed, road_start_s=config.start_time_s, t_end_s=duration,
                            start=args.start, length=args.length)
    res = simulate_vehicle(vehicle, config, road=args.road, speed=args.speed, duration=duration, seed=args.seed,
                           overrides=parse_set(args.set), progress=True)
    check_window(res, vehicle, args.start, args.length)
    path = animate(res, vehicle, out, start=args.start, length=args.length, frame_dt=args.frame_dt, fps=args.fps, scale=args.scale)
    n = int(args.length / args.frame_dt + 1e-9) + 1
    print(f"{vehicle.name}: movie {args.start:g}-{args.start + args.length:g} s, {n} frames -> {path}")
    return 0
