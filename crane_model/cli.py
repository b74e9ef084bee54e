"""Command line: ``crane-sim <command> ...``.

Bad input prints one line ``error: <field> = <value> is invalid: allowed ...``
on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import warnings
from collections.abc import Sequence

from .commands.options import JOINTS_HELP, UNITS, UNITS_HELP
from .core.errors import CraneSimError


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"error: {self.prog}: {message}\n")


#: subcommands that parse their own arguments: name -> (module in crane_model.commands, its entry taking the argv
#: after the name, the one-line help of the listing)
OWN_PARSER = {
    "boom": ("boom", "run", "boom finite-element model: mass, frequencies, support forces"),
    "export-c": ("export", "run_export_c", "write a stand-alone C simulator project (SUNDIALS CVODE)"),
    "export-fmu": ("export", "run_export_fmu", "write an FMI 2.0 Model Exchange FMU"),
}


def build_parser() -> argparse.ArgumentParser:
    from .commands import quarter_truck

    ap = _Parser(prog="crane-sim", description="Heavy-vehicle road-load simulator (cranes with boom dollies, truck + semi-trailer).")
    ap.add_argument("--version", action="version", version=f"crane-sim {__import__('crane_model').__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")

    quarter_truck.add_parser(sub)

    for name, (_, _, text) in OWN_PARSER.items():  # listed here, parsed by their own modules
        sub.add_parser(name, help=text, add_help=False)

    sm = sub.add_parser("simulate", help="a configured vehicle on a road: per-axle loads, run directory")
    sm.add_argument("target", metavar="PRESET_OR_FILE", help="preset name (crane-sim presets) or a configuration TOML file")
    sm.add_argument("--road", default=None, help="good|average|poor|A|iso:C|sine:F,AMP[,STOP]|FILE[@SPACING] (default: the configuration's)")
    sm.add_argument("--speed", type=float, default=None, help="forward speed, m/s (default: the configuration's)")
    sm.add_argument("--duration", type=float, default=None, help="simulated time, s, including the first second at rest")
    sm.add_argument("--seed", type=int, default=None, help="random road seed")
    sm.add_argument("--dt", type=float, default=None, help="output sample interval, s (default: the configuration's, 0.001)")
    sm.add_argument("--settle", type=float, default=None, metavar="S", help="leave out S s more after each tire meets the road "
                    "from its statistics (default: the configuration's, 0: each tire's statistics start when it meets the road)")
    sm.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a runtime parameter, repeatable; VALUE in SI "
                    "or with a unit as in a configuration file: dolly_1.k_s=\"600 kN/m\"")
    sm.add_argument("--out", metavar="DIR", help="run directory, replaced if it holds an earlier run (default runs/<name>, "
                    "always the latest run: an earlier one there is kept as runs/<name>-N)")
    sm.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    sm.add_argument("--units", choices=UNITS, default="si", help=UNITS_HELP)
    sm.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
    add_engine_options(sm)
    sm.set_defaults(func=_lazy("simulate"))

    md = sub.add_parser("modes", help="eigenmodes of the linearised vehicle; sprung mode shapes below 5 Hz")
    md.add_argument("target", metavar="PRESET_OR_FILE")
    md.add_argument("--json", action="store_true", help="print the modes (frequency, damping, sprung shape) as one JSON object")
    md.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
    md.add_argument("--plot", metavar="FILE", help="mode-shape plot (PNG or SVG)")
    md.add_argument("--freq-file", metavar="FILE", help="tab-separated frequency file with the mode shapes")
    md.set_defaults(func=_lazy("modes"))

    _add_spectral_commands(sub)
    _add_optimize_command(sub)

    pr = sub.add_parser("presets", help="list the shipped configurations, or write one out as a file to edit")
    pr.add_argument("--json", action="store_true", help="print the list as JSON (name, carrier, dolly, boom, description per preset)")
    pr.add_argument("--write", nargs=2, metavar=("PRESET", "FILE"),
                    help="write PRESET's configuration to FILE (parent folders are created; - writes to stdout)")
    pr.add_argument("--force", action="store_true", help="overwrite FILE")
    pr.set_defaults(func=_lazy("presets"))
    _add_output_commands(sub)
    ui = sub.add_parser("ui", help="the report's screens in the browser: choose, edit, run, summary window, data manager")
    ui.add_argument("--port", type=int, default=8050, help="TCP port (default 8050; 0: any free port)")
    ui.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    ui.add_argument("--runs", default="runs", metavar="DIR", help="runs folder: the data manager's run directories (default ./runs)")
    ui.add_argument("--no-browser", action="store_true", help="do not open a browser window")
    ui.set_defaults(func=_lazy("ui"))
    _order_and_describe(sub)
    return ap


ENGINE_HELP = ("integration engine: auto (the C engine, SUNDIALS in generated C, where libsundials-dev and libsuitesparse-dev "
               "are installed, else casadi with a warning), c, or casadi (SUNDIALS through CasADi); default "
               "crane_model.engines.DEFAULT_ENGINE (casadi); "
               "docs/performance.md")


def add_engine_options(parser) -> None:
    """--engine, --rtol, --atol (simulate, sweep)."""
    parser.add_argument("--engine", choices=("auto", "c", "casadi"), default=None, help=ENGINE_HELP)
    parser.add_argument("--rtol", type=float, default=None, help="integrator relative tolerance (default: the configuration's, 1e-8)")
    parser.add_argument("--atol", type=float, default=None, help="integrator absolute tolerance (default: the configuration's, 1e-10)")


#: the order of ``crane-sim --help``: the main job first, then what works on its results, then the studies and tools
COMMAND_ORDER = ("simulate", "presets", "plot", "report", "compare", "ui", "sweep", "study", "modes", "spectral", "sensitivity", "optimize", "animate",
                 "quarter-truck", "boom", "export-c", "export-fmu")


def _order_and_describe(sub: argparse._SubParsersAction) -> None:
    """List the subcommands in :data:`COMMAND_ORDER`; each one's --help opens with its one-line description."""
    # argparse lists subcommands in the order they were added; reorder its two records of them
    rank = {name: i for i, name in enumerate(COMMAND_ORDER)}
    sub._choices_actions.sort(key=lambda a: rank.get(a.dest, len(rank)))
    sub.choices = dict(sorted(sub.choices.items(), key=lambda kv: rank.get(kv[0], len(rank))))
    for action in sub._choices_actions:
        parser = sub.choices[action.dest]
        if parser.description is None and action.help:
            parser.description = action.help[0].upper() + action.help[1:] + "."


def _add_output_commands(sub) -> None:
    """Subcommands working on run directories: plot, report, compare, sweep (report 5.4.3, Table 5.1, Ch. 7)."""
    pl = sub.add_parser("plot", help="per-run figures of a run directory into RUN_DIR/figures")
    pl.add_argument("run_dir", metavar="RUN_DIR")
    pl.add_argument("--what", default="all", help="all, or some of road,forces,histogram,gaussian,histogram_gaussian,"
                    "normalised_gaussian,psd,power,load,dlc,connections (comma-separated)")
    pl.add_argument("--axles", default=None, help="axles for per-axle figures: 1,3 or 2-4 (default all)")
    pl.add_argument("--svg", action="store_true", help="also write SVG")
    pl.add_argument("--units", choices=UNITS, default="si", help="figure units: si (kN, mm; default) or us (lbf, in)")
    pl.add_argument("--out", metavar="DIR", help="figure folder (default RUN_DIR/figures)")
    pl.add_argument("--modes", action="store_true", help="mark the sprung modes on the PSD (from RUN_DIR/config.toml); "
                    "also writes mode_shapes.png and frequency_out.txt")
    pl.add_argument("--mode-freqs", metavar="F1,F2", help="mark these frequencies (Hz) on the PSD")
    pl.set_defaults(func=_lazy("plot"))

    rp = sub.add_parser("report", help="one self-contained HTML page of a run directory (figures embedded)")
    rp.add_argument("run_dir", metavar="RUN_DIR")
    rp.add_argument("--out", metavar="FILE.html", help="output file (default RUN_DIR/report.html)")
    rp.add_argument("--axles", default=None, help="axles for per-axle figures (default all)")
    rp.add_argument("--modes", action="store_true", help="mark the sprung modes on the PSD (from RUN_DIR/config.toml)")
    rp.add_argument("--mode-freqs", metavar="F1,F2", help="mark these frequencies (Hz) on the PSD")
    rp.set_defaults(func=_lazy("report"))

    cp = sub.add_parser("compare", help="compare run directories with the same axle layout (Gaussian, load, DLC)")
    cp.add_argument("run_dirs", metavar="RUN_DIR", nargs="+")
    cp.add_argument("--labels", help="one label per run, comma-separated (default the run names)")
    cp.add_argument("--axles", default=None, help="axles to show (default all)")
    cp.add_argument("--what", default=None, help="some of gaussian,normalised_gaussian,load,dlc (default all)")
    cp.add_argument("--out", metavar="DIR", help="output folder (default ./comparison)")
    cp.add_argument("--svg", action="store_true", help="also write SVG")
    cp.add_argument("--strict", action="store_true", help="also require the same suspension groups (tandems)")
    cp.add_argument("--units", choices=UNITS, default="si", help="figure units: si (kN; default) or us (lbf); the table stays SI")
    cp.add_argument("--title", help="text put in every figure title (the data manager's user title)")
    cp.set_defaults(func=_lazy("compare"))

    sw = sub.add_parser("sweep", help="parameter study: one runtime parameter over values, same seeded road, one compilation")
    sw.add_argument("target", metavar="PRESET_OR_FILE", help="preset, configuration TOML, or quarter-truck:SUSPENSION")
    sw.add_argument("--param", help="runtime parameter name (see --list-params); boom.frequency_hz sweeps the boom frequency in Hz")
    grp = sw.add_mutually_exclusive_group()
    grp.add_argument("--values", help="v1,v2,... in SI units")
    grp.add_argument("--range", help="start:stop:n (n points, ends included)")
    sw.add_argument("--config-param", metavar="KEY", help="instead of --param: a configuration key rebuilt per point, e.g. "
                    "boom_params.load_block (kg), boom_params.dolly_position (m), boom_params.stiffness_target (Hz)")
    sw.add_argument("--list-params", action="store_true", help="list the runtime parameters and their values, then exit")
    sw.add_argument("--road", default=None, help="road spec (default: the configuration's)")
    sw.add_argument("--speed", type=float, default=None, help="forward speed, m/s")
    sw.add_argument("--duration", type=float, default=None, help="simulated time per point, s (incl. the first second at rest)")
    sw.add_argument("--seed", type=int, default=None, help="random road seed (the same road for every point)")
    sw.add_argument("--dt", type=float, default=1e-3, help="output sample interval, s")
    sw.add_argument("--set", action="append", metavar="NAME=VALUE", help="override another runtime parameter, repeatable")
    sw.add_argument("--axles", default=None, help="axles in the std plot (default all)")
    sw.add_argument("--out", metavar="DIR", help="output folder (default sweeps/<name>_<param>)")
    sw.add_argument("--svg", action="store_true")
    sw.add_argument("--json", action="store_true", help="print the result as JSON")
    sw.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
    add_engine_options(sw)
    sw.add_argument("--workers", type=int, default=None, metavar="N", help="worker processes of the local dask cluster "
                    "running the points (default: one per core)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="run the points on an existing dask scheduler tcp://HOST:PORT")
    sw.set_defaults(func=_lazy("sweep"))

    st = sub.add_parser("study", help="a study at scale (grid, list, Latin hypercube, Sobol x roads x speeds x seeds) on "
                        "dask.distributed, into one Parquet dataset; resumable")
    st.add_argument("file", metavar="STUDY.toml", help="study file (docs/studies.md; examples/studies/)")
    st.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler tcp://HOST:PORT (default: a local cluster "
                    "on 127.0.0.1)")
    st.add_argument("--workers", type=int, default=None, metavar="N", help="worker processes of the local cluster (default: one per core)")
    st.add_argument("--out", metavar="DIR", help="study folder (default studies/<name>); a rerun into it continues the study")
    st.add_argument("--max-points", type=int, default=None, metavar="K", help="run at most K of the points not yet done, then stop")
    st.add_argument("--json", action="store_true", help="print the run summary as JSON")
    st.set_defaults(func=_lazy("study"))

    an = sub.add_parser("animate", help="the crane movie: pitch-plane vehicle over a time window, axle forces beside it (GIF/MP4)")
    an.add_argument("target", metavar="PRESET_OR_FILE")
    an.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
    an.add_argument("--start", type=float, required=True, help="window start, s (after the last axle has met the road)")
    an.add_argument("--length", type=float, default=2.0, help="window length, s (default 2)")
    an.add_argument("--duration", type=float, default=None, help="simulated time, s (default start + length)")
    an.add_argument("--road", default=None, help="road spec (default: the configuration's)")
    an.add_argument("--speed", type=float, default=None, help="forward speed, m/s")
    an.add_argument("--seed", type=int, default=None, help="random road seed")
    an.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a runtime parameter (SI), repeatable")
    an.add_argument("--frame-dt", type=float, default=0.025, help="time between frames, s (default 0.025, as the report)")
    an.add_argument("--fps", type=float, default=None, help="playback frames per second (default real time)")
    an.add_argument("--scale", type=float, default=20.0, help="exaggeration of the vertical motion (default 20)")
    an.add_argument("--out", metavar="FILE", help="movie.gif (default) or .mp4 (needs ffmpeg)")
    an.set_defaults(func=_lazy("animate"))


def _add_spectral_commands(sub) -> None:
    """spectral and sensitivity: the linearised vehicle on a stationary random road (crane_model.spectral)."""
    for name, text in (("spectral", "per-axle loads, lift-off and road damage from the road PSD (linearised, no time stepping)"),
                       ("sensitivity", "exact elasticities of the spectral DLC / std / damage to every parameter, ranked")):
        c = sub.add_parser(name, help=text)
        c.add_argument("target", metavar="PRESET_OR_FILE", help="preset, configuration TOML, or quarter-truck:SUSPENSION")
        if name == "sensitivity":
            c.add_argument("--metric", required=True, help="dlc|std|damage[:AXLE_OR_GROUP] (axle number, tire name or group)")
            c.add_argument("--param", action="append", metavar="NAME", help="only these parameters (default every settable one)")
            c.add_argument("--plot", metavar="FILE", help="tornado plot of the largest elasticities (PNG or SVG)")
            c.add_argument("--top", type=int, default=20, help="rows in the table (0: all; --json has all)")
            c.add_argument("--time-domain", action="store_true", help="instead: common-random-number central differences "
                           "of the nonlinear model over seeded roads, with their standard error (slow: 2 runs per parameter and seed)")
            c.add_argument("--seeds", type=int, default=10, help="with --time-domain: seeded roads (default 10)")
            c.add_argument("--duration", type=float, default=30.0, help="with --time-domain: s of road per run (default 30)")
            c.add_argument("--step", type=float, default=0.05, help="with --time-domain: relative step of each parameter (default 0.05)")
        c.add_argument("--road", default=None, help="good|average|poor|A|iso:C[:slope|:spectral] (default: the configuration's)")
        c.add_argument("--speed", type=float, default=None, help="forward speed, m/s (default: the configuration's)")
        c.add_argument("--set", action="append", metavar="NAME=VALUE",
                       help="override a runtime parameter, repeatable: SI, or a vehicle's value with a unit ('600 kN/m')")
        c.add_argument("--exponent", type=int, default=4, help="road-damage exponent n of E[F^n]/P^n (default 4)")
        c.add_argument("--json", action="store_true", help="print one JSON object")
        c.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
        c.set_defaults(func=_lazy(name))


def _add_optimize_command(sub) -> None:
    """optimize: spectral optimisation of runtime parameters, checked in the time domain (crane_model.spectral.optimize)."""
    op = sub.add_parser("optimize", help="gradient-based optimisation of suspension settings on the spectral metrics, "
                        "checked in the time domain")
    op.add_argument("target", metavar="PRESET_OR_FILE")
    op.add_argument("--vary", action="append", metavar="NAME[=LO:HI]", required=True,
                    help="a settable runtime parameter and its bounds (SI; default 0.25x-4x its value within its range), repeatable")
    op.add_argument("--objective", required=True, help="dlc|std|damage[:AXLE_OR_GROUP] (no selector: mean over every axle); "
                    "a group is a suspension group or a vehicle part (carrier, dolly, truck, trailer): its summed force; "
                    "GROUP/axles: the mean over its axles")
    op.add_argument("--constraint", action="append", metavar="SPEC",
                    help="deflection:COMP=LO:HI (m) | stroke:COMP=LIMIT:PROB | pressure:COMP=LO:HI (Pa, static +- 3 std) | "
                         "liftoff=PROB, repeatable")
    op.add_argument("--road", default=None, help="stationary road (default: the configuration's)")
    op.add_argument("--speed", type=float, default=None, help="forward speed, m/s (default: the configuration's)")
    op.add_argument("--set", action="append", metavar="NAME=VALUE", help="start from these runtime parameter values")
    op.add_argument("--exponent", type=int, default=4, help="road-damage exponent n (default 4)")
    op.add_argument("--seeds", type=int, default=10, help="seeded roads of the time-domain check (default 10; 0: no check)")
    op.add_argument("--duration", type=float, default=30.0, help="s of road per time-domain run (default 30)")
    op.add_argument("--max-iter", type=int, default=60, help="optimiser iterations (default 60)")
    op.add_argument("--joints", choices=("stiff", "exact"), default=None, help=JOINTS_HELP)
    op.add_argument("--out", metavar="DIR", required=True, help="output folder (replaced if it exists)")
    op.add_argument("--json", action="store_true", help="print report.json to stdout")
    op.set_defaults(func=_lazy("optimize"))


def _lazy(name: str):
    def call(args: argparse.Namespace) -> int:
        import importlib

        return importlib.import_module(f"crane_model.commands.{name}").command(args)

    return call




def _dispatch(argv: list[str]) -> int:
    if argv and argv[0] in OWN_PARSER:
        import importlib

        module, entry, _ = OWN_PARSER[argv[0]]
        return getattr(importlib.import_module(f"crane_model.commands.{module}"), entry)(argv[1:])
    args = build_parser().parse_args(argv)
    return args.func(args)


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    """Warnings on the command line: ``warning: <message>``, one line (no source line)."""
    return f"warning: {message}\n"


def _silence_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so the interpreter's final flush stays quiet."""
    with contextlib.suppress(OSError, ValueError, AttributeError):  # no stdout to silence
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns the exit code.

    0 done; 2 bad input (one line ``error: ...`` on stderr); 1 a file-system
    error outside crane-sim's own checks (one line too); 130 Ctrl-C (one line
    saying what was interrupted, e.g. the simulated time reached); 141 (as if
    killed by SIGPIPE) when the reader of stdout went away (``| head``): quietly.
    """
    from .progress import Interrupted, end_line

    argv = list(sys.argv[1:] if argv is None else argv)
    formatwarning, warnings.formatwarning = warnings.formatwarning, _one_line_warning
    try:
        try:
            try:
                return _dispatch(argv)
            finally:
                warnings.formatwarning = formatwarning
                sys.stdout.flush()  # a closed pipe shows here (also after --help), not in the interpreter's exit
        except CraneSimError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
    except KeyboardInterrupt as e:
        end_line()
        print(str(e) if isinstance(e, Interrupted) and str(e) else "interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        _silence_stdout()
        return 141
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        print(f"error: {where}{e.strerror or e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
