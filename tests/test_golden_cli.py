"""The CLI's JSON outputs are those of the golden files (see ``tests/golden_cli.py``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from golden_cli import COMMANDS, run

GOLDEN = Path(__file__).parent / "data" / "golden_cli"


def test_every_golden_file_has_its_command() -> None:
    """No golden file is left over from a command no longer run, and none is missing."""
    assert sorted(p.stem for p in GOLDEN.glob("*.json")) == sorted(name for name, _ in COMMANDS)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "argv"), COMMANDS, ids=[name for name, _ in COMMANDS])
def test_cli_output_is_golden(name: str, argv: list[str]) -> None:
    """Exit code, JSON lines and error lines identical to the golden file's, timings masked."""
    expected = json.loads((GOLDEN / f"{name}.json").read_text(encoding="utf-8"))
    # through JSON, so tuples and lists (and key order) compare as they were written
    got = json.loads(json.dumps(run(name, argv), sort_keys=True))
    assert got == expected, f"oopgis {' '.join(argv)}: output differs from {name}.json"
