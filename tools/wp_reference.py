#!/usr/bin/env python3
"""Work-precision against a DOP853 reference (issue 11, BENCHMARKS.md):
right-hand-side evaluations per flight at the same final error, ascent
against scipy's DOP853, rtol 1e-6 ... 1e-12.

The flight is the independent check's (tests/data/reference-flight.toml: the
Z-MAP on rotating Kerbin with drag) from the pad to the top of the atmosphere.
tools/reference_flight.py flies it with scipy's solve_ivp(method="DOP853")
(written from the equations, not from the Rust source); ascent flies the same
flight cut at the same instant (`simulate --max-time`, no telemetry samples
after the first, so DOP853's interpolant is built only where an event needs
it, as scipy's is).

The final error of a run is the distance of its end position from the same
tool's own tight run (scipy at rtol 1e-13, near its floor of 100 ulps;
ascent's DOP853 at 1e-14, beyond the grid of runs compared): each tool against
the exact solution of its own model, as the two models differ (their tight
references are printed) by more than the smallest errors compared. For every scipy tolerance the table gives the
fewest evaluations any ascent run needed to be at least as accurate (both
methods, rtol on a grid of 4 points per decade from 1e-5 to 10^-13.5): a
conservative figure, as the grid can only overshoot the accuracy asked for;
and the same for each method alone (dopri5 is ascent's default).

At scipy's rtol 1e-12 the errors compared are near 1e-9 m, about 2e-15 of
the radius: a few rounding errors of the position, and ascent's candidates
come within a factor 3 of its own reference (rtol 1e-14 is its floor), so
that row is at the limit of what double precision can tell apart.

    tools/wp_reference.py [BINARY]

BINARY defaults to target/release/ascent.
"""

import contextlib
import io
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

import reference_flight  # noqa: E402  (the scipy flight)

VEHICLE = os.path.join(ROOT, "tests", "data", "reference-flight.toml")
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "ascent")
SCIPY_RTOLS = [10.0 ** -k for k in range(6, 13)]
ASCENT_RTOLS = [10.0 ** (-k / 4.0) for k in range(20, 55)]


def scipy_flight(rtol):
    argv = sys.argv
    sys.argv = ["reference_flight.py", VEHICLE, "--method", "DOP853", "--rtol", repr(rtol)]
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            reference_flight.main()
    finally:
        sys.argv = argv
    d = json.loads(out.getvalue())
    r = [d["atmosphere_exit_x_m"], d["atmosphere_exit_y_m"], d["atmosphere_exit_z_m"]]
    return d["atmosphere_exit_t_s"], r, d["nfev"]


def ascent_flight(method, rtol, t_end):
    cmd = [BIN, "simulate", VEHICLE, "--json", "--integrator", method, "--rtol", repr(rtol),
           "--max-time", f"{t_end!r}s", "--sample-interval", "100000s"]
    d = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    return d["end_position_m"], d["solver"]["rhs_evaluations"]


def main():
    t_ref, r_scipy_ref, n_scipy_ref = scipy_flight(1e-13)
    r_ascent_ref, n_ascent_ref = ascent_flight("dop853", 1e-14, t_ref)
    print(f"scipy reference: rtol 1e-13, {n_scipy_ref} evaluations; ascent reference: dop853 rtol 1e-14,"
          f" {n_ascent_ref} evaluations; the two references differ by {math.dist(r_scipy_ref, r_ascent_ref):.1e} m")
    runs = []
    for method in ("dopri5", "dop853"):
        for rtol in ASCENT_RTOLS:
            r, n = ascent_flight(method, rtol, t_ref)
            runs.append((n, math.dist(r, r_ascent_ref), method, rtol))
    print()
    print("| scipy rtol | scipy RHS | scipy error | ascent: fewest RHS at least as accurate | its error | method, rtol"
          " | ascent/scipy | dopri5 alone | dop853 alone |")
    print("|---|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for rtol in SCIPY_RTOLS:
        _, r, n = scipy_flight(rtol)
        err = math.dist(r, r_scipy_ref)
        ok = [run for run in runs if run[1] <= err]
        alone = []
        for method in ("dopri5", "dop853"):
            mine = [run for run in ok if run[2] == method]
            alone.append(f"{min(mine)[0]} ({min(mine)[0] / n:.2f})" if mine else "none")
        if not ok:
            print(f"| {rtol:g} | {n} | {err:.2e} m | none as accurate | | | | {alone[0]} | {alone[1]} |")
            worst = math.inf
            continue
        best = min(ok)
        worst = max(worst, best[0] / n)
        print(f"| {rtol:g} | {n} | {err:.2e} m | {best[0]} | {best[1]:.2e} m | {best[2]} {best[3]:.2g} |"
              f" {best[0] / n:.2f} | {alone[0]} | {alone[1]} |")
    print()
    print(f"largest ratio (ascent's fewest over scipy's): {worst:.2f}")


if __name__ == "__main__":
    main()
