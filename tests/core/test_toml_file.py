"""The one TOML reader: the document, the caller's error for bad TOML, InputError for an unreadable file."""

from __future__ import annotations

import pytest

from crane_model.core.errors import InputError
from crane_model.core.toml_file import read_toml


class _NotToml(Exception):
    """The caller's own error type for a file that is not TOML."""


def test_reads_the_document(tmp_path):
    path = tmp_path / "a.toml"
    path.write_text('name = "x"\n[run]\nspeed = 20.0\n')
    assert read_toml(path, "config", _NotToml) == {"name": "x", "run": {"speed": 20.0}}


def test_bad_toml_raises_the_callers_error_with_the_decoder_message(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("name = [\n")
    with pytest.raises(_NotToml) as info:
        read_toml(path, "config", _NotToml)
    assert "end of document" in str(info.value)


def test_unreadable_file_is_input_error_naming_the_field(tmp_path):
    with pytest.raises(InputError) as info:
        read_toml(tmp_path, "study", _NotToml)  # a directory
    assert info.value.field == "study" and info.value.value == str(tmp_path)
    assert info.value.allowed.startswith("a readable file (")
