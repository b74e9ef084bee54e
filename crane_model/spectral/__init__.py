"""Spectral road loads of the linearised vehicle: statistics, road damage and exact sensitivities, no time stepping."""

from .grid import FrequencyGrid, frequency_grid
from .road import RoadSpectrum, road_spectrum
from .stats import SpectralResult, spectral_statistics

__all__ = ["FrequencyGrid", "RoadSpectrum", "SpectralResult", "frequency_grid", "road_spectrum", "spectral_statistics"]
