"""The notebook-style examples of examples/python/ run whole, as a reader runs them."""

import runpy

import pytest


@pytest.mark.parametrize("name", ["quickstart.py"])
def test_example_runs(root, name, capsys):
    runpy.run_path(str(root / "examples/python" / name), run_name="__main__")
    out = capsys.readouterr().out
    assert "outcome: orbit" in out and "most propellant left" in out


def test_readme_python_tour_quotes_the_bindings(root):
    """The figures of the README's "From Python" block are what the bindings give."""
    import ascent

    readme = (root / "README.md").read_text()
    tour = readme[readme.index("### From Python"):]
    block = tour[tour.index("```python"):]
    block = block[: block.index("\n```\n")]
    flight = ascent.simulate(ascent.load())
    assert f"({flight.outcome!r}, {flight.final_orbit.periapsis_altitude_m!r})" in block
    for name in ("t_s", "altitude_m", "phase"):
        assert f'"{name}"' in block and name in flight.telemetry
    assert f'"{flight.telemetry["phase"][0]}"' in block
