"""crane-sim: symbolic-to-numeric model compiler for heavy-vehicle road-load dynamics.

Sub-models are written in CasADi, assembled into one ODE with named states,
inputs, outputs and runtime parameters, compiled to C, integrated with
SUNDIALS CVODES and linearised at static equilibrium.
"""

__version__ = "0.1.0"
