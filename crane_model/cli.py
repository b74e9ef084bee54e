"""Command line: ``crane-sim <command> ...``.

Bad input prints one line ``error: <field> = <value> is invalid: allowed ...``
on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .core.errors import CraneSimError


def _quarter_truck(args: argparse.Namespace) -> int:
    from .studies.quarter_truck import QuarterTruckCase, analyse, plot_comparison

    case = QuarterTruckCase(
        args.suspension,
        tire=args.tire,
        axle=args.axle,
        sprung_kg=args.sprung_mass,
        line_diameter_m=args.line_diameter,
        line_length_m=args.line_length,
        pressure_pa=args.pressure,
        speed_m_s=args.speed,
    )
    res = analyse(case)
    out = res.to_json()
    if args.simulate is not None:
        from .studies.quarter_truck_time import simulate_case

        sim = simulate_case(case, duration=args.simulate, road=args.road, seed=args.seed)
        out["simulation"] = sim
    if args.plot:
        plot_comparison([res], args.plot, title=f"quarter truck, {case.suspension}")
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"quarter truck, {case.suspension} (tire {case.tire}, {case.axle} axle, sprung {case.sprung_kg:g} kg per side)")
    print(f"  bounce peak    {res.bounce_hz:6.2f} Hz")
    print(f"  wheel-hop peak {res.wheel_hop_hz:6.2f} Hz")
    print("  eigenmodes: " + ", ".join(f"{e['freq_hz']:.2f} Hz (zeta {e['damping_ratio']:.3f})" for e in res.eigen))
    print("  static tire force per axle: " + ", ".join(f"{f / 1e3:.2f} kN" for f in res.static_tire_force_N))
    if "simulation" in out:
        print(out["simulation"]["table"])
    if args.plot:
        print(f"  plot: {args.plot}")
    return 0


def _boom(argv: list[str]) -> int:
    from .boom.tool import run

    return run(argv)


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"error: {self.prog}: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    from .studies.quarter_truck import SUSPENSIONS, TIRES, AXLES

    ap = _Parser(prog="crane-sim", description="Heavy-vehicle road-load simulator (cranes with boom dollies, truck + semi-trailer).")
    ap.add_argument("--version", action="version", version=f"crane-sim {__import__('crane_model').__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    q = sub.add_parser("quarter-truck", help="quarter truck of report Ch. 6: eigenmodes, frequency response, optional time run")
    q.add_argument("--suspension", required=True, choices=SUSPENSIONS)
    q.add_argument("--tire", default="wide-single", choices=list(TIRES))
    q.add_argument("--axle", default="steering", choices=list(AXLES), help="unsprung mass: steering or drive axle")
    q.add_argument("--sprung-mass", type=float, default=4440.0, help="sprung mass per side of the tandem, kg (default 4440)")
    q.add_argument("--line-diameter", type=float, default=0.0127, help="hydraulic line diameter, m (hydro-pneumatic)")
    q.add_argument("--line-length", type=float, default=1.22, help="hydraulic line length, m (hydro-pneumatic)")
    q.add_argument("--pressure", type=float, default=1.0342e7, help="operating pressure the rams are sized for, Pa (hydro-pneumatic)")
    q.add_argument("--speed", type=float, default=20.0, help="forward speed, m/s")
    q.add_argument("--simulate", type=float, metavar="SECONDS", help="also run the compiled model in time for SECONDS")
    q.add_argument("--road", default="average", help="road for --simulate: good|average|poor|iso:C|sine:F,AMP|FILE (default average)")
    q.add_argument("--seed", type=int, default=1, help="seed of the random road (default 1)")
    q.add_argument("--json", action="store_true", help="print one JSON object")
    q.add_argument("--plot", metavar="FILE", help="write the frequency-response plot (PNG or SVG)")
    q.set_defaults(func=_quarter_truck)

    sub.add_parser("boom", help="boom finite-element model: mass, frequencies, support forces", add_help=False)

    sm = sub.add_parser("simulate", help="a configured vehicle on a road: per-axle loads, run directory")
    sm.add_argument("target", metavar="PRESET_OR_FILE", help="preset name (crane-sim presets) or a configuration TOML file")
    sm.add_argument("--road", default=None, help="good|average|poor|A|iso:C|sine:F,AMP[,STOP]|FILE[@SPACING] (default: the configuration's)")
    sm.add_argument("--speed", type=float, default=None, help="forward speed, m/s (default: the configuration's)")
    sm.add_argument("--duration", type=float, default=None, help="simulated time, s, including the first second at rest")
    sm.add_argument("--seed", type=int, default=None, help="random road seed")
    sm.add_argument("--dt", type=float, default=1e-3, help="output sample interval, s (default 0.001)")
    sm.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a runtime parameter (SI), repeatable")
    sm.add_argument("--out", metavar="DIR", help="run directory (default runs/<name>)")
    sm.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    sm.set_defaults(func=_lazy("simulate"))

    md = sub.add_parser("modes", help="eigenmodes of the linearised vehicle; sprung mode shapes below 5 Hz")
    md.add_argument("target", metavar="PRESET_OR_FILE")
    md.add_argument("--json", action="store_true")
    md.add_argument("--plot", metavar="FILE", help="mode-shape plot (PNG or SVG)")
    md.add_argument("--freq-file", metavar="FILE", help="tab-separated frequency file with the mode shapes")
    md.set_defaults(func=_lazy("modes"))

    pr = sub.add_parser("presets", help="list the shipped configurations, or write one out as a file to edit")
    pr.add_argument("--json", action="store_true")
    pr.add_argument("--write", nargs=2, metavar=("PRESET", "FILE"), help="write PRESET's configuration to FILE")
    pr.add_argument("--force", action="store_true", help="overwrite FILE")
    pr.set_defaults(func=_lazy("presets"))
    return ap


def _lazy(name: str):
    def call(args: argparse.Namespace) -> int:
        import importlib

        return importlib.import_module(f"crane_model.commands.{name}").command(args)

    return call


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv and argv[0] == "boom":
            return _boom(argv[1:])
        args = build_parser().parse_args(argv)
        return args.func(args)
    except CraneSimError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
