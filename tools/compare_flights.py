#!/usr/bin/env python3
"""Fly the same corpus of vehicles and missions with two `ascent` binaries and
compare every output: the JSON summary and the CSV telemetry numerically (to a
relative tolerance), the text summary and budget byte for byte.

Used when restructuring: behaviour must stay the same on many flights, not
only on the tests. The corpus: generated vehicles on several missions and
flag sets (the seed's sequence and the closed loop), and every file of
`vehicles/` on its own mission (added 2026-12-25: until then no case flew
the closed loop, the library's default).

    tools/compare_flights.py OLD_BINARY NEW_BINARY [--rtol 1e-9] [--keep DIR] [--ignore-work]

Exit status 0 when every case agrees, 1 otherwise (each difference printed).
`--ignore-work` leaves out the solver's work counters (right-hand-side and
event-function evaluations, in the JSON and on the text summary's "Solver:"
line): a change that flies the same flight with less work changes them and
nothing else. The steps, accepted and rejected, are still compared.
"""

import argparse
import csv
import glob
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from strapons import strap_on_stages  # noqa: E402  (the one strap-on vehicle generator)

ZMAP_STAGES = """
[[stage]]
name = "boosters"
burns_with_next = true
dry_mass_kg = 1975.0
propellant_kg = 5625.0
engines = [{ count = 2, mass_flow_kg_s = 118.71, exhaust_velocity_sl_m_s = 1667.1, exhaust_velocity_vac_m_s = 1912.3 }]

[[stage]]
name = "core"
dry_mass_kg = 4207.0
propellant_kg = 4000.0
engines = [{ mass_flow_kg_s = 68.51, exhaust_velocity_sl_m_s = 2451.7, exhaust_velocity_vac_m_s = 3138.1 }]

[[stage]]
name = "upper"
dry_mass_kg = 788.0
propellant_kg = 2300.0
engines = [{ mass_flow_kg_s = 17.73, exhaust_velocity_sl_m_s = 833.6, exhaust_velocity_vac_m_s = 3383.3 }]

[[stage]]
name = "kick"
dry_mass_kg = 45.0
propellant_kg = 200.0
engines = [{ mass_flow_kg_s = 0.65, exhaust_velocity_sl_m_s = 784.5, exhaust_velocity_vac_m_s = 3089.1 }]
"""

HEAD = """name = "{name}"
[aero]
drag_coefficient = {cd}
diameter_m = {d}
[payload]
mass_kg = {payload}
"""


def vehicles():
    zmap = HEAD.format(name="Z-MAP", cd=0.52, d=5.14, payload=1840.0) + ZMAP_STAGES
    slim = HEAD.format(name="slim Z-MAP", cd=0.3, d=1.25, payload=1000.0) + ZMAP_STAGES
    strap = HEAD.format(name="strap-ons", cd=0.3, d=3.0, payload=2000.0) + strap_on_stages(9, 900.0, 4000.0, 30.0)
    three = HEAD.format(name="three", cd=0.3, d=2.0, payload=500.0) + """
[[stage]]
name = "first"
dry_mass_kg = 3000.0
propellant_kg = 30000.0
engines = [{ count = 3, mass_flow_kg_s = 50.0, isp_sl_s = 270.0, isp_vac_s = 300.0 }]
[[stage]]
name = "second"
dry_mass_kg = 800.0
propellant_kg = 7000.0
engines = [{ mass_flow_kg_s = 25.0, isp_sl_s = 250.0, isp_vac_s = 330.0 }]
[[stage]]
name = "third"
dry_mass_kg = 150.0
propellant_kg = 1200.0
engines = [{ mass_flow_kg_s = 4.0, isp_sl_s = 150.0, isp_vac_s = 340.0 }]
"""
    return {"zmap": zmap, "slim": slim, "strap": strap, "three": three}


MISSIONS = {
    "seed": "",
    "table": """
[mission]
body = "kerbin-seed"
drag = false
target = { apoapsis_m = 80000.0, periapsis_m = 80000.0 }
guidance = { program = "pitch-table", by = "time", points = [[0.0, 90.0], [10.0, 85.0], [40.0, 60.0], [90.0, 30.0], [150.0, 5.0], [300.0, 0.0]] }
""",
    "table-alt": """
[mission]
body = "kerbin"
drag = true
target = { apoapsis_m = 90000.0, periapsis_m = 75000.0 }
guidance = { program = "pitch-table", by = "altitude", points = [[0.0, 90.0], [5000.0, 75.0], [20000.0, 45.0], [45000.0, 15.0], [70000.0, 0.0]] }
throttle = { max_acceleration_g = 3.0 }
""",
    "turn": """
[mission]
body = "kerbin"
drag = true
target = { apoapsis_m = 80000.0, periapsis_m = 80000.0 }
guidance = { program = "gravity-turn", kick_speed_m_s = 60.0, kick_angle_deg = 6.0 }
throttle = { max_dynamic_pressure_pa = 20000.0 }
""",
    "turn-alt": """
[mission]
body = "earth"
drag = true
target = { apoapsis_m = 200000.0, periapsis_m = 180000.0 }
launch = { latitude_deg = 28.5, altitude_m = 0.0, azimuth_deg = 90.0 }
guidance = { program = "gravity-turn", kick_altitude_m = 500.0, kick_angle_deg = 4.0 }
""",
}

FLAG_SETS = [
    [],
    ["--drag"],
    ["--integrator", "rk4", "--step", "0.05s"],
    ["--cutoff", "flat-field"],
    ["--rotation", "--latitude", "28", "--azimuth", "70"],
    ["--rtol", "1e-7", "--max-accel", "4"],
    ["--guidance", "gravity-turn", "--kick-speed", "40m/s", "--kick-angle", "5"],
    ["--tau", "60s", "--target-altitude", "100km"],
    ["--body", "earth", "--target-altitude", "200km"],
    ["--max-accel", "3", "--drag"],
    ["--upper", "closed-loop"],
    ["--upper", "closed-loop", "--rotation", "--latitude", "28.5", "--inclination", "40"],
]

# The library's launchers, each on its own mission (the closed loop, parking
# orbits, doglegs, engine cut-offs, thrust curves): flown as the files say,
# and at a looser tolerance.
LIBRARY_FLAGS = [[], ["--rtol", "1e-7"]]


def run(binary, args, cwd):
    p = subprocess.run([binary] + args, capture_output=True, cwd=cwd, timeout=600)
    return p.returncode, p.stdout, p.stderr


def close(a, b, rtol):
    if isinstance(a, float) and isinstance(b, float):
        if math.isnan(a) and math.isnan(b):
            return True
        if math.isinf(a) or math.isinf(b):
            return a == b
        return abs(a - b) <= rtol * max(abs(a), abs(b), 1.0)
    return a == b


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return x


# The solver's work counters (`--ignore-work`).
WORK_KEYS = (".solver.rhs_evaluations", ".solver.event_evaluations")
WORK_TEXT = re.compile(r"\d+ right-hand-side evaluations")
IGNORED = set()


def compare_json(a, b, rtol, path, diffs):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in a:
            if f"{path}.{k}" in IGNORED:
                continue
            if k not in b:
                diffs.append(f"{path}.{k}: missing in new")
            else:
                compare_json(a[k], b[k], rtol, f"{path}.{k}", diffs)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append(f"{path}: length {len(a)} -> {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, rtol, f"{path}[{i}]", diffs)
        return
    x = float(a) if isinstance(a, (int, float)) and not isinstance(a, bool) else a
    y = float(b) if isinstance(b, (int, float)) and not isinstance(b, bool) else b
    if not close(x, y, rtol):
        diffs.append(f"{path}: {a!r} -> {b!r}")


def compare_csv(a, b, rtol, diffs):
    ra = list(csv.reader(io.StringIO(a.decode())))
    rb = list(csv.reader(io.StringIO(b.decode())))
    if not ra or not rb:
        diffs.append("csv header differs")
        return
    # Columns are only ever appended: compare the old ones, note nothing
    # for the new ones (the telemetry schema's rule).
    n = len(ra[0])
    if rb[0][:n] != ra[0] or len(rb[0]) < n:
        diffs.append("csv header differs")
        return
    if len(ra) != len(rb):
        diffs.append(f"csv rows {len(ra)} -> {len(rb)}")
        return
    bad = 0
    for i, (x, y) in enumerate(zip(ra[1:], rb[1:])):
        for col, u, v in zip(ra[0], x, y):
            if not close(num(u), num(v), rtol):
                bad += 1
                if bad <= 5:
                    diffs.append(f"csv row {i + 1} {col}: {u} -> {v}")
    if bad > 5:
        diffs.append(f"csv: {bad} cells differ in all")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--keep")
    ap.add_argument("--quick", action="store_true", help="fewer flag sets")
    ap.add_argument("--ignore-work", action="store_true", help="leave out the solver's evaluation counters")
    args = ap.parse_args()
    if args.ignore_work:
        IGNORED.update(WORK_KEYS)
    args.old = os.path.abspath(args.old)
    args.new = os.path.abspath(args.new)
    work = args.keep or tempfile.mkdtemp(prefix="ascent-compare-")
    os.makedirs(work, exist_ok=True)
    files = []
    for vname, vtext in vehicles().items():
        for mname, mtext in MISSIONS.items():
            path = os.path.join(work, f"{vname}-{mname}.toml")
            with open(path, "w") as f:
                f.write(vtext + mtext)
            files.append(path)
    flag_sets = FLAG_SETS[:3] if args.quick else FLAG_SETS
    library = sorted(glob.glob(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "vehicles", "*.toml")))
    runs = [(path, flag_sets) for path in [None] + files] + [(path, LIBRARY_FLAGS) for path in library]
    cases = 0
    failed = 0
    for path, sets in runs:
        vehicle = [] if path is None else [path]
        for flags in sets:
            for cmd in ("simulate", "budget"):
                if cmd == "budget" and any(f in flags for f in ("--integrator", "--cutoff", "--rtol", "--guidance",
                                                                 "--tau", "--max-q", "--max-accel")):
                    continue
                cases += 1
                diffs = []
                label = f"{cmd} {os.path.basename(path) if path else '(embedded)'} {' '.join(flags)}"
                base = [cmd] + vehicle + flags
                oa = run(args.old, base + ["--json"], work)
                ob = run(args.new, base + ["--json"], work)
                if oa[0] != ob[0]:
                    diffs.append(f"exit {oa[0]} -> {ob[0]}: {ob[2].decode()[:300]}")
                elif oa[0] == 0:
                    compare_json(json.loads(oa[1]), json.loads(ob[1]), args.rtol, "", diffs)
                ta = run(args.old, base, work)
                tb = run(args.new, base, work)
                text_a, text_b = ta[1].decode(), tb[1].decode()
                if args.ignore_work:
                    text_a, text_b = WORK_TEXT.sub("N right-hand-side evaluations", text_a), WORK_TEXT.sub(
                        "N right-hand-side evaluations", text_b
                    )
                if ta[0] == 0 and text_a != text_b:
                    la, lb = text_a.splitlines(), text_b.splitlines()
                    for x, y in zip(la, lb):
                        if x != y:
                            diffs.append(f"text: {x!r} -> {y!r}")
                            break
                    else:
                        diffs.append(f"text: {len(la)} lines -> {len(lb)}")
                if cmd == "simulate" and oa[0] == 0:
                    ca = run(args.old, base + ["-o", "-"], work)
                    cb = run(args.new, base + ["-o", "-"], work)
                    compare_csv(ca[1], cb[1], args.rtol, diffs)
                if diffs:
                    failed += 1
                    print(f"DIFF {label}")
                    for d in diffs[:12]:
                        print(f"    {d}")
    print(f"{cases - failed} agree, {failed} differ (of {cases} cases)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
