"""Implementations of the CLI commands (argument parsing lives in ``crane_model.cli``)."""
