"""Rigid bodies: carrier, dolly, quarter-truck block (heave, optionally pitch)."""
