"""Suspension sub-models: one module each, each with one build function.

leaf_spring, walking_beam, spring_mounted_walking_beam, hydro_pneumatic, air_ride.
"""
