"""Suspension sub-models: one module each, each with one build function and one ``TEMPLATE``.

leaf_spring, walking_beam, spring_mounted_walking_beam, hydro_pneumatic, air_ride. ``template`` holds the
record a sub-model declares about itself; ``registry`` collects every module's ``TEMPLATE`` (adding a
suspension: docs/architecture_suspension.md).
"""
