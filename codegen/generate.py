"""Generate C for a system's kernels in one pass, stamped with what it is."""

from __future__ import annotations

import hashlib
import os
import tempfile
from dataclasses import dataclass

import casadi as ca

from crane_model import __version__
from crane_model.assembly import System


@dataclass(frozen=True)
class GeneratedSource:
    """C source of a system's kernels.

    Attributes:
        model: C identifier of the model (prefix of every function).
        source: the C text.
        digest: SHA-256 of the text (the cache key's main part).
        functions: names of the generated functions.
    """

    model: str
    source: str
    digest: str
    functions: tuple[str, ...]


def c_identifier(name: str) -> str:
    """A valid C identifier made from a model name."""
    s = "".join(ch if ch.isalnum() else "_" for ch in name)
    return s if s and not s[0].isdigit() else f"m_{s}"


def kernel_functions(system: System) -> list[ca.Function]:
    """The functions compiled for ``system``: ODE right-hand side, its Jacobian, outputs.

    With exact joints also the DAE form (x, joint forces z) -> (dx/dt, joint residual)
    and its Jacobian, which stays sparse (``crane_model.simulate`` integrates it with IDAS).
    """
    model = c_identifier(system.name)
    x, u, p = system.x, system.u, system.p
    ode = ca.Function(f"{model}_ode", [x, u, p], [system.ode], ["x", "u", "p"], ["ode"])
    # CasADi's external() looks for "jac_<name>" to get the Jacobian of an external function.
    jac = ode.jacobian()
    out = ca.Function(f"{model}_out", [x, u, p], [system.y], ["x", "u", "p"], ["y"])
    if system.joints is None:
        return [ode, jac, out]
    j = system.joints
    dae = ca.Function(f"{model}_dae", [x, j.forces, u, p], [j.ode, j.residual], ["x", "z", "u", "p"], ["ode", "alg"])
    return [ode, jac, out, dae, dae.jacobian()]


def _stamp(system: System, model: str) -> str:
    lines = [
        f"crane-sim {__version__} generated model '{system.name}' (C identifier {model})",
        f"CasADi {ca.__version__}. Form: dx/dt = f(x, u, p), y = g(x, u, p). SI units.",
        "states x:",
        *[f"  x[{i}] {s.name} [{s.unit}] {s.description}" for i, s in enumerate(system.states)],
        "inputs u:",
        *[f"  u[{i}] {v.name} [{v.unit}]" for i, v in enumerate(system.inputs)],
        "parameters p:",
        *[f"  p[{i}] {n} [{q.unit}]: {q.description}" for i, (n, q) in enumerate(zip(system.parameter_names, system.parameters))],
        "outputs y:",
        *[f"  y[{i}] {o.name} [{o.unit}]" for i, o in enumerate(system.outputs)],
    ]
    return "/*\n" + "\n".join(" * " + ln.replace("*/", "* /") for ln in lines) + "\n */\n"


def generate(system: System) -> GeneratedSource:
    """Generate the C source of ``system``'s kernels (no file is left behind)."""
    model = c_identifier(system.name)
    funcs = kernel_functions(system)
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator(f"{model}.c", {"with_header": False, "casadi_real": "double"})
        for f in funcs:
            cg.add(f)
        cg.generate(tmp + os.sep)  # writes into tmp, no change of working directory
        with open(os.path.join(tmp, f"{model}.c")) as fh:
            body = fh.read()
    text = _stamp(system, model) + body
    digest = hashlib.sha256(text.encode()).hexdigest()
    return GeneratedSource(model=model, source=text, digest=digest, functions=tuple(f.name() for f in funcs))
