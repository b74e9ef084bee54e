"""Comparison of several runs (the report's data manager, 5.4.3), without its six-run limit.

:func:`check_comparable` accepts runs whose axle layouts match: the same
number of axles and each axle in the same vehicle part (carrier / dolly /
truck / trailer). Otherwise it raises one :class:`InputError` saying which
run differs and how. A different partition into suspension groups (a
walking-beam tandem against two independent leaf springs, as in report
Figure 7.4) is reported as a note, or refused with ``strict=True``.

The data part only: the layout check, the labels and the text / CSV tables.
The comparison figures and :func:`~crane_model.plots.compare.compare_runs`
(figures + files) are in :mod:`crane_model.plots.compare` (plots draw from
results, never the reverse).
"""

from __future__ import annotations

from ..core.errors import InputError
from .rundir import RunData, as_run


def _partition(labels: list[str]) -> list[tuple[int, ...]]:
    seen: dict[str, list[int]] = {}
    for i, g in enumerate(labels):
        seen.setdefault(g, []).append(i + 1)
    return [tuple(v) for v in seen.values()]


def _fmt_partition(p) -> str:
    return " | ".join("+".join(str(i) for i in g) for g in p)


def layout_difference(a: RunData, b: RunData, *, names: tuple[str, str] | None = None, strict: bool = False) -> str | None:
    """Why the axle layouts of ``a`` and ``b`` are not comparable, or None if they are.

    Comparable: the same number of axles and each axle in the same vehicle part
    (carrier / dolly / truck / trailer). With ``strict`` the axles must also
    form the same suspension groups (tandems).
    """
    na, nb = names or (a.name, b.name)
    if a.n_axles != b.n_axles:
        return f"{nb!r} has {b.n_axles} axles, {na!r} has {a.n_axles}"
    for x, y in zip(a.axles, b.axles):
        if x.group != y.group:
            return f"axle {x.index} belongs to the {x.group or '?'} in {na!r} but to the {y.group or '?'} in {nb!r}"
    if strict:
        return grouping_difference(a, b, names=(na, nb))
    return None


def grouping_difference(a: RunData, b: RunData, *, names: tuple[str, str] | None = None) -> str | None:
    """How the suspension groups (tandems) of ``a`` and ``b`` differ, or None."""
    na, nb = names or (a.name, b.name)
    pa, pb = _partition(a.suspensions), _partition(b.suspensions)
    if pa != pb:
        return f"suspension groups differ: {na!r} groups axles {_fmt_partition(pa)}, {nb!r} groups {_fmt_partition(pb)}"
    return None


def check_comparable(runs: list[RunData], labels: list[str] | None = None, *, strict: bool = False) -> list[str]:
    """Raise InputError unless every run has the axle layout of the first; returns notes on grouping differences."""
    if len(runs) < 1:
        raise InputError("runs", 0, "at least one run directory")
    labels = labels or [r.name for r in runs]
    notes = []
    for r, lab in zip(runs[1:], labels[1:]):
        why = layout_difference(runs[0], r, names=(labels[0], lab), strict=strict)
        if why:
            raise InputError("runs", str(r.path or r.name), f"runs with the same axle layout as {labels[0]!r} ({why})")
        note = grouping_difference(runs[0], r, names=(labels[0], lab))
        if note:
            notes.append(note)
    return notes


def load_runs(items, labels=None) -> tuple[list[RunData], list[str]]:
    """Runs (RunData, run-directory paths or RunResults) and their labels (unique; default: run names)."""
    runs = [as_run(x) for x in items]
    if labels is None or (isinstance(labels, str) and not labels.strip()):
        labels = [r.name for r in runs]
        if len(set(labels)) < len(labels):
            labels = [r.path.name if r.path is not None else f"{r.name} #{k + 1}" for k, r in enumerate(runs)]
        if len(set(labels)) < len(labels):
            labels = [f"{lab} #{k + 1}" for k, lab in enumerate(labels)]
    else:
        if isinstance(labels, str):
            labels = [s.strip() for s in labels.split(",")]
        labels = list(labels)
        if len(labels) != len(runs):
            raise InputError("--labels", ",".join(labels), f"{len(runs)} labels separated by commas, one per run")
    return runs, labels


def comparison_table(runs: list[RunData], labels: list[str], axles=None) -> str:
    """Text table: per axle and run, static, mean, std (kN) and DLC."""
    idx = runs[0].select(axles)
    w = max(8, *(len(lab) for lab in labels)) + 1
    wa = max(6, *(len(runs[0].axles[i].label) for i in idx)) + 1
    head = f"{'axle':<{wa}} {'run':<{w}} {'static kN':>10} {'mean kN':>10} {'std kN':>9} {'DLC':>7}"
    rows = [head, "-" * len(head)]
    for i in idx:
        for r, lab in zip(runs, labels):
            s = r.statistics[i]
            rows.append(f"{r.axles[i].label:<{wa}} {lab:<{w}} {r.axles[i].static_N / 1e3:10.2f} {s.mean_N / 1e3:10.2f} {s.std_N / 1e3:9.3f} {s.dlc:7.4f}")
    return "\n".join(rows) + "\n"


def comparison_csv(runs: list[RunData], labels: list[str], axles=None) -> str:
    idx = runs[0].select(axles)
    rows = ["axle,run,static_N,mean_N,std_N,dlc"]
    for i in idx:
        for r, lab in zip(runs, labels):
            s = r.statistics[i]
            rows.append(f"{i + 1},\"{lab}\",{r.axles[i].static_N:.8g},{s.mean_N:.8g},{s.std_N:.8g},{s.dlc:.6g}")
    return "\n".join(rows) + "\n"
