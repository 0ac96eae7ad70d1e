# %% [markdown]
# # ascent from Python: a quick start
#
# A notebook-style tour (the `# %%` cells open as cells in Jupyter with
# jupytext, VS Code or Spyder; `python examples/python/quickstart.py` runs
# it whole). Install first: `pip install ./python` from the repository.
# python/tests/test_examples.py runs this file as a test.

# %%
import numpy as np

import ascent

# %% [markdown]
# ## Load a vehicle
# `ascent.load()` is the embedded Z-MAP kit (vehicles/zmap.toml);
# `ascent.load("vehicles/saturn-v.toml")` a file, `ascent.loads(text)` a string.

# %%
zmap = ascent.load()
print(zmap.name, "from", zmap.source, f"- lift-off mass {zmap.lift_off_mass_kg:.0f} kg")

# %% [markdown]
# ## Fly it
# The summary has the field names of `ascent simulate --json`; its keys are
# attributes too.

# %%
flight = ascent.simulate(zmap)
orbit = flight.final_orbit
print(f"outcome: {flight.outcome} after {flight.end_t_s:.1f} s")
print(f"orbit: {orbit.periapsis_altitude_m / 1e3:.1f} x {orbit.apoapsis_altitude_m / 1e3:.1f} km")
dv = flight.delta_v
print(f"delta-v: ideal {dv.ideal_m_s:.0f} m/s, gravity loss {dv.gravity_loss_m_s:.0f} m/s")
for event in flight.events[:4]:
    print(f"  {event.t_s:7.1f} s  {event.name} {event.stage or ''}")

# %% [markdown]
# ## Telemetry as NumPy arrays
# One array per column of the CSV (`ascent simulate -o flight.csv`);
# `flight.to_pandas()` gives a DataFrame when pandas is installed.

# %%
t = flight.telemetry
burning = t["throttle"] > 0
i = int(np.argmax(t["dynamic_pressure_pa"]))
print(f"{len(t['t_s'])} samples; max q {t['dynamic_pressure_pa'][i]:.0f} Pa at {t['t_s'][i]:.0f} s")
print(f"burning {np.count_nonzero(burning)} samples, highest {t['altitude_m'].max() / 1e3:.1f} km")

# %% [markdown]
# ## The textbook budget, and a tune

# %%
b = ascent.budget(zmap)
print(f"budget: available {b.available.dv_effective_m_s:.0f} m/s, margin {b.margin_m_s:.0f} m/s")
tuned, best = ascent.tune(zmap, rtol=1e-6)
print(f"tuned in {best.tuning.flights_flown} flights: "
      f"{best.final_orbit.periapsis_altitude_m / 1e3:.1f} x {best.final_orbit.apoapsis_altitude_m / 1e3:.1f} km")

# %% [markdown]
# ## A small sweep
# Many flights on the core's threads (the GIL released): a table of one row
# per flight, the columns of `ascent sweep`'s CSV.

# %%
table = ascent.sweep(zmap, {"mission.guidance.tau_s": (150.0, 190.0, 9)}, rtol=1e-6)
for tau, outcome, left in zip(table["mission.guidance.tau_s"], table["outcome"], table["propellant_left_kg"]):
    print(f"  tau {tau:5.1f} s: {outcome:<12} {left:7.1f} kg left")
best_tau = table["mission.guidance.tau_s"][int(np.nanargmax(np.where(table["outcome"] == "orbit", table["propellant_left_kg"], np.nan)))]
print("most propellant left at tau =", best_tau, "s")
