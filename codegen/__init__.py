"""Code generation: C for a system's kernels, compiled, cached by content hash, loaded.

* :mod:`codegen.generate` collects every function of a system and writes one
  stamped C file in one pass (``<model>_ode``, ``jac_<model>_ode``,
  ``<model>_out``).
* :mod:`codegen.build` compiles it with the system C compiler into a shared
  library, cached by the SHA-256 of the source and the compiler command.
* :mod:`codegen.model` loads the library (or, with no compiler, falls back to
  CasADi's interpreter with a warning).
"""

from .model import CompiledModel, compile_system

__all__ = ["CompiledModel", "compile_system"]
