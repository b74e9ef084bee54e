"""`--joints`: the command line switches the joint mode and rejects anything else in one line."""

from __future__ import annotations

import json

from crane_model.cli import main


def test_modes_with_exact_joints_lose_the_kilohertz_modes(capsys):
    assert main(["modes", "truck-semi", "--json"]) == 0
    stiff = json.loads(capsys.readouterr().out)
    assert main(["modes", "truck-semi", "--json", "--joints", "exact"]) == 0
    exact = json.loads(capsys.readouterr().out)
    assert max(m["freq_hz"] for m in stiff["modes"]) > 500.0
    assert max(m["freq_hz"] for m in exact["modes"]) < 50.0


def test_bad_joint_mode_is_one_line(capsys):
    try:
        code = main(["simulate", "truck-semi", "--joints", "rigid"])
    except SystemExit as e:  # argparse choices
        code = e.code
    assert code == 2
    err = capsys.readouterr().err
    assert "--joints" in err and "rigid" in err and err.strip().count("\n") == 0
