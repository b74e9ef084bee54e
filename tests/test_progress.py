"""The progress bar: one redrawn line on a terminal, a few plain lines (no carriage return) elsewhere."""

from __future__ import annotations

import io

from crane_model.progress import ProgressBar


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def drive(stream) -> str:
    bar = ProgressBar("run 10 s", delay_s=0.0, stream=stream)
    for k in range(1, 21):
        bar(k / 20)
    return stream.getvalue()


def test_not_a_terminal_gets_plain_lines():
    text = drive(io.StringIO())
    assert "\r" not in text
    lines = text.splitlines()
    # first shown at 5 %, then at 25, 50, 75 and 100 %
    assert [ln.split(":")[1].split("%")[0].strip() for ln in lines] == ["5", "25", "50", "75", "100"]
    assert all(ln.startswith("run 10 s: ") for ln in lines)
    assert "left" not in lines[-1]


def test_terminal_gets_one_redrawn_line():
    text = drive(Terminal())
    assert text.count("\r") == 20 and text.count("\n") == 1 and text.endswith("\n")
    assert "100.0 %" in text.rsplit("\r", 1)[1]


def test_quick_run_draws_nothing():
    s = io.StringIO()
    bar = ProgressBar("quick", delay_s=60.0, stream=s)
    for k in range(1, 11):
        bar(k / 10)
    assert s.getvalue() == ""
