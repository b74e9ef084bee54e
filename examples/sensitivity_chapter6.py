"""Report Chapter 6's quarter-truck variations recast as exact sensitivities (issue 17 study a).

    python examples/sensitivity_chapter6.py [--road average] [--speed 20] [--out FILE.md]

The report (6.3-6.4, Figures 6.7-6.12) varies, on the tandem quarter truck
of each suspension: tire type (stiffness), unsprung mass, sprung mass, and
for the hydro-pneumatic one the line diameter, line length and operating
pressure; it judges the effect from the tire-force response plots. Here
each variation is the elasticity d ln std(F) / d ln p of the spectral
dynamic tire force (mean over the two axles), exact (AD through the
equilibrium), at the report's base case (``case_overrides``), on a
stationary random road. A quantity the report changes through several
parameters is the sum of their elasticities (tire: k_t and b_t of every
tire, as the wide-single -> dual change scales both; the operating
pressure p = load / A_p: -elasticity of A_p). Prints the table and the
ranking checks against the report's text (its Summary, 6.5).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.special import ndtr

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from crane_model.results.files import atomic_write_text
from crane_model.spectral.sensitivity import spectral_gradient
from crane_model.studies.quarter_truck import (
    QuarterTruckCase,
    build_quarter_truck,
    case_overrides,
)


#: The report's variations: {label: [(parameter, sign), ...]} per suspension (elasticities summed, sign -1: p ~ 1/parameter).
def variations(susp: str) -> dict[str, list[tuple[str, float]]]:
    if susp in ("leaf-spring", "air-ride"):
        axles = ("axle_1", "axle_2")
        return {"tire (k_t, b_t)": [(f"{a}.{k}", 1.0) for a in axles for k in ("k_t", "b_t")],
                "unsprung mass": [(f"{a}.m_a", 1.0) for a in axles], "sprung mass": [("sprung.M", 1.0)]}
    if susp in ("walking-beam", "spring-mount-walking-beam"):
        return {"tire (k_t, b_t)": [("tandem.k_t", 1.0), ("tandem.b_t", 1.0)],
                "unsprung mass": [("tandem.M_b", 1.0), ("tandem.I_b", 1.0)], "sprung mass": [("sprung.M", 1.0)]}
    return {"tire (k_t, b_t)": [("tandem.k_t", 1.0), ("tandem.b_t", 1.0)], "unsprung mass": [("tandem.m_a", 1.0)],
            "sprung mass": [("sprung.M", 1.0)], "line diameter": [("tandem.D", 1.0)], "line length": [("tandem.L", 1.0)],
            "operating pressure": [("tandem.A_p", -1.0)]}


SUSPENSIONS = ("walking-beam", "leaf-spring", "hydro-pneumatic", "air-ride")


def elasticities(susp: str, road: str, speed: float) -> tuple[dict[str, float], float, float]:
    """{variation: elasticity of the mean tire-force std}, that std (N) and the largest Gaussian P(F<0), at the report's base case."""
    system = build_quarter_truck(susp)
    p = system.parameter_vector(case_overrides(system, QuarterTruckCase(susp)))
    var = variations(susp)
    names = sorted({n for v in var.values() for n, _ in v})
    g = spectral_gradient(system, p, road, speed=speed, parameters=names)
    std, dstd = g.metric("std")
    tires = [i for i, k in enumerate(g.kinds) if k == "axle"]
    el = dstd[tires] * g.values[None, :] / std[tires, None]
    mean_el = el.mean(axis=0)
    lift = float(np.max(ndtr(-g.tire_static_N / np.sqrt(g.tire_var))))
    return {lab: float(sum(s * mean_el[names.index(n)] for n, s in v)) for lab, v in var.items()}, float(std[tires].mean()), lift


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--road", default="average")
    ap.add_argument("--speed", type=float, default=20.0)
    ap.add_argument("--out", default=None, help="also write the Markdown to this file")
    args = ap.parse_args(argv)
    res = {s: elasticities(s, args.road, args.speed) for s in SUSPENSIONS}
    labels = list(variations("hydro-pneumatic"))
    lines = [f"Elasticity d ln std(F_tire) / d ln p, mean of the two axles, report base case, road {args.road}, {args.speed:g} m/s", "",
             "| suspension | std kN | P(F<0) | " + " | ".join(labels) + " |", "|---|---:|---:|" + "---:|" * len(labels)]
    for s, (el, std, lift) in res.items():
        lines.append(f"| {s} | {std / 1e3:.2f} | {lift:.2g} | " + " | ".join(f"{el[k]:+.3f}" if k in el else "" for k in labels) + " |")
    hp = res["hydro-pneumatic"][0]
    wb = res["walking-beam"][0]
    ls, ar = res["leaf-spring"][0], res["air-ride"][0]
    def big(el, k):
        return max(el, key=lambda q: abs(el[q])) == k

    checks = [
        ("hydro-pneumatic is most sensitive to the line diameter (6.4.1, 6.5)", big(hp, "line diameter"),
         f"diameter {hp['line diameter']:+.2f} is the largest"),
        ("line length is as significant as the diameter (6.4.2)", abs(hp["line length"]) > 0.5 * abs(hp["line diameter"]),
         f"length {hp['line length']:+.2f} against diameter {hp['line diameter']:+.2f} (locally, at 1.22 m)"),
        ("operating pressure: notable, less than the line; lower pressure lowers the force (6.4.3)",
         0 < hp["operating pressure"] < abs(hp["line diameter"]), f"pressure {hp['operating pressure']:+.2f}"),
        ("walking beam is sensitive to the sprung mass (6.5)", abs(wb["sprung mass"]) > max(abs(ls["sprung mass"]), abs(ar["sprung mass"])),
         f"{wb['sprung mass']:+.2f} against leaf {ls['sprung mass']:+.2f}, air {ar['sprung mass']:+.2f}"),
        ("walking beam is sensitive to tire stiffness (6.5)", abs(wb["tire (k_t, b_t)"]) > 0.2,
         f"{wb['tire (k_t, b_t)']:+.3f} (Gaussian lift-off {100 * res['walking-beam'][2]:.0f} %: the linear answer is not valid there)"),
        ("leaf spring and air ride are fairly insensitive to tire and mass (6.5)",
         max(abs(v) for e in (ls, ar) for v in e.values()) < 0.2,
         f"tire {ls['tire (k_t, b_t)']:+.2f} / {ar['tire (k_t, b_t)']:+.2f}: the largest elasticity of both"),
        ("walking beam loads highest, leaf spring next, hydro-pneumatic and air ride lowest (6.5)",
         res["walking-beam"][1] > res["leaf-spring"][1] > max(res["hydro-pneumatic"][1], res["air-ride"][1]),
         "std " + ", ".join(f"{k} {v[1] / 1e3:.1f} kN" for k, v in res.items())),
    ]
    lines += ["", "| the report says | agree | elasticities |", "|---|---|---|"]
    lines += [f"| {t} | {'yes' if ok else 'no'} | {why} |" for t, ok, why in checks]
    n_ok = sum(ok for _, ok, _ in checks)
    lines += ["", f"{n_ok} of {len(checks)} statements agree."]
    text = "\n".join(lines) + "\n"
    if args.out:
        atomic_write_text(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
