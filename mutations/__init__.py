"""Curated mutation check: deliberate physics mistakes that the test suite must catch (issue 16)."""
