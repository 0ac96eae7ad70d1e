#!/usr/bin/env python3
"""Fly N Z-MAP variants (tau swept over 150..190 s) three ways and print the
time per flight: the Rust batch API (`ascent sweep`, no CSV written), the
Python batch API (`ascent.sweep`), and a Python loop of `ascent.simulate`
(telemetry off). The overhead per flight is each Python figure minus the
Rust one. Best of --repeat runs. For BENCHMARKS.md (issue 21, item 1).

    python3 tools/bench_python.py [--n 10000] [--threads 1] [--binary target/release/ascent]
"""

import argparse
import subprocess
import time

import ascent

FIELD = "mission.guidance.tau_s"


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=10_000)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--binary", default="target/release/ascent")
    a = p.parse_args()
    n, threads = a.n, a.threads
    zmap = ascent.load()
    taus = [150.0 + 40.0 * i / (n - 1) for i in range(n)]

    cmd = [a.binary, "sweep", "--vary", f"{FIELD}=150:190:{n}", "--threads", str(threads), "--json"]
    rust = best(lambda: subprocess.run(cmd, check=True, capture_output=True), a.repeat)
    batch = best(lambda: ascent.sweep(zmap, {FIELD: (150.0, 190.0, n)}, threads=threads), a.repeat)

    def loop():
        for tau in taus:
            ascent.simulate(zmap.with_values({FIELD: tau}), sample_interval_s=None).final_orbit.apoapsis_altitude_m

    # The loop is one thread whatever --threads says.
    looped = best(loop, a.repeat)
    per = lambda s: s / n * 1e6  # noqa: E731
    print(f"{n} flights, {threads} thread(s), best of {a.repeat}:")
    print(f"  Rust batch API (ascent sweep --json): {rust:8.3f} s  {per(rust):8.1f} us/flight")
    print(f"  Python ascent.sweep:                  {batch:8.3f} s  {per(batch):8.1f} us/flight"
          f"  (overhead {per(batch) - per(rust):+.1f} us/flight)")
    if threads == 1:
        print(f"  Python loop of ascent.simulate:       {looped:8.3f} s  {per(looped):8.1f} us/flight"
              f"  (overhead {per(looped) - per(rust):+.1f} us/flight)")


if __name__ == "__main__":
    main()
