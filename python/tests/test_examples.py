"""The notebook-style examples of examples/python/ run whole, as a reader runs them."""

import runpy

import pytest


@pytest.mark.parametrize("name", ["quickstart.py"])
def test_example_runs(root, name, capsys):
    runpy.run_path(str(root / "examples/python" / name), run_name="__main__")
    out = capsys.readouterr().out
    assert "outcome: orbit" in out and "most propellant left" in out
