"""cli.py runs ``crane_model.commands.<name>.command`` for subcommand ``<name>`` (``-`` read as ``_``)."""

from __future__ import annotations

import importlib

from crane_model import cli


def _subcommands() -> dict:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return sub.choices


def test_every_subcommand_has_a_module_of_its_name_with_a_command():
    names = [n for n in _subcommands() if n not in cli.OWN_PARSER]
    assert "quarter-truck" in names and "simulate" in names
    for name in names:
        module = importlib.import_module(f"crane_model.commands.{name.replace('-', '_')}")
        assert callable(getattr(module, "command", None)), name


def test_dispatch_runs_the_named_modules_command(monkeypatch):
    from crane_model.commands import presets

    seen = []
    monkeypatch.setattr(presets, "command", lambda args: seen.append(args.command) or 7)
    assert cli.main(["presets"]) == 7 and seen == ["presets"]
