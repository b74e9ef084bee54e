"""Shared fixtures: an isolated C cache per test session."""

import os
import tempfile

import pytest

_CACHE = tempfile.mkdtemp(prefix="crane-sim-test-cache-")
os.environ.setdefault("CRANE_SIM_CACHE", _CACHE)


@pytest.fixture(scope="session")
def cache_dir() -> str:
    return os.environ["CRANE_SIM_CACHE"]
