"""Shared fixtures: the repository root and the binary to compare with."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def binary() -> str:
    """The `ascent` binary: $ASCENT_BIN, else the workspace's release or
    debug build, else one on PATH; the comparisons skip without one."""
    candidates = [os.environ.get("ASCENT_BIN"), ROOT / "target/release/ascent", ROOT / "target/debug/ascent"]
    for c in candidates:
        if c and pathlib.Path(c).is_file():
            return str(c)
    found = shutil.which("ascent")
    if found is None:
        pytest.skip("no ascent binary (cargo build, or set ASCENT_BIN)")
    return found
