"""Force laws: tire, linear spring-damper, adiabatic gas, laminar fluid line.

A law maps deflections and rates to forces (or pressures to flows); it knows
nothing about where it sits. Topologies (walking beam, trailing arm, axle,
bodies, boom) live in ``suspensions/``, ``bodies/`` and ``boom/``.
"""
