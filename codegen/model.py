"""A system's kernels as callable CasADi functions: compiled C, or the interpreter."""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca

from crane_model.assembly import System
from crane_model.progress import activity

from .build import CompilerUnavailable, build
from .generate import generate, kernel_functions


@dataclass(eq=False)
class CompiledModel:
    """Kernels of one system.

    Attributes:
        system: the assembled system.
        ode: CasADi Function (x, u, p) -> ode.
        out: CasADi Function (x, u, p) -> y.
        dae: with exact joints, CasADi Function (x, z, u, p) -> (ode, alg), z the
            joint forces (None otherwise).
        backend: ``"compiled"`` (generated C, shared library) or ``"interpreter"``.
        library: path of the shared library (None for the interpreter).
        from_cache: True when the library came from the cache.
        generate_s, compile_s: seconds spent generating C and compiling it.
        solver_cache: objects an integration engine built for this model, by engine name
            (integrators holding a road table, output maps); see :mod:`crane_model.engines`.
    """

    system: System
    ode: ca.Function
    out: ca.Function
    backend: str
    library: Path | None = None
    dae: ca.Function | None = None
    from_cache: bool = False
    generate_s: float = 0.0
    compile_s: float = 0.0
    solver_cache: dict = field(default_factory=dict, repr=False)


def compile_system(system: System, *, backend: str = "compiled") -> CompiledModel:
    """Generate, compile (cached) and load ``system``'s kernels.

    ``backend="interpreter"`` skips code generation. If no C compiler works,
    a warning is issued and the interpreter is used instead.
    """
    if backend not in ("compiled", "interpreter"):
        raise ValueError(f"backend must be 'compiled' or 'interpreter', not {backend!r}")
    if backend == "compiled":
        t0 = time.perf_counter()
        with activity(f"generating the C code of {system.name}"):
            src = generate(system)
        t_gen = time.perf_counter() - t0
        try:
            lib = build(src)
        except CompilerUnavailable as e:
            warnings.warn(f"{e}; falling back to CasADi's interpreter (slower)", RuntimeWarning, stacklevel=2)
        else:
            ode = ca.external(f"{src.model}_ode", str(lib.path))
            out = ca.external(f"{src.model}_out", str(lib.path))
            dae = ca.external(f"{src.model}_dae", str(lib.path)) if system.joints is not None else None
            return CompiledModel(system, ode, out, "compiled", lib.path, dae, lib.from_cache, t_gen, lib.compile_s)
    funcs = kernel_functions(system)
    dae = funcs[3] if system.joints is not None else None
    return CompiledModel(system, funcs[0], funcs[2], "interpreter", dae=dae)
