"""Reading a TOML input file: the one reader of vehicle, boom and study files."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import InputError


def read_toml(path: Path, field: str, not_toml: Callable[[str], Exception]) -> dict[str, Any]:
    """The TOML document of the file at ``path``.

    Args:
        path: the file.
        field: the field an unreadable file is reported under (``"config"``, ``"boom"``, ``"study"``).
        not_toml: the error to raise for a file that is not valid TOML, given the decoder's message
            (each kind of file reports it in its own error type).

    Raises:
        InputError: the file cannot be read (``field`` = the path, "a readable file (reason)").
        Exception: ``not_toml(message)`` for a file that is not valid TOML.
    """
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise not_toml(str(exc)) from None
    except OSError as exc:
        raise InputError(field, str(path), f"a readable file ({exc.strerror})") from None
