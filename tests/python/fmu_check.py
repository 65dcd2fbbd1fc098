"""FMPy checks of BatWing.fmu: validate, simulate as CS and ME, and start on the trim.

Usage: python fmu_check.py PATH/TO/BatWing.fmu   (exit status 0 = all checks passed)
"""
import math
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

fmu = sys.argv[1]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


problems = validate_fmu(fmu)
check(problems == [], f"fmpy validate: {problems or 'no problems'}")
md = read_model_description(fmu)
check(md.coSimulation is not None and md.modelExchange is not None, "CS and ME interfaces declared")
check(len(md.derivatives) == 8, f"8 state derivatives ({len(md.derivatives)})")

states = ["x", "z", "pitch", "vx", "vz", "pitch_rate"]
for fmi_type in ["CoSimulation", "ModelExchange"]:
    r = simulate_fmu(fmu, fmi_type=fmi_type, stop_time=0.3, output_interval=1e-3,
                     output=states + ["lift", "thrust", "power", "aoa_quarter"])
    finite = all(np.all(np.isfinite(r[n])) for n in r.dtype.names)
    check(finite and len(r) >= 300, f"{fmi_type}: 0.3 s simulated, {len(r)} rows, all finite")
    check(r["x"][-1] > 1.0, f"{fmi_type}: the body flies forward (X = {r['x'][-1]:.3f} m)")

# Start on the trimmed orbit at 5 m/s, flat wing, fold 45°.
trim = {"start_on_trim": True, "trim_speed": 5.0, "trim_twist": 1.0, "trim_fold": math.radians(45.0)}
probe = simulate_fmu(fmu, fmi_type="CoSimulation", start_values=trim, stop_time=1e-3,
                     output_interval=1e-3, output=["frequency"])
f = float(probe["frequency"][0])
T = 1.0 / f
check(0.5 < f < 100.0, f"trimmed frequency {f:.6f} Hz")
# The FMU's internal step at the trim's own step T/N (N = the steps_per_wingbeat parameter),
# so that it integrates the very discretisation the trim made periodic.
n = int(float(next(v.start for v in md.modelVariables if v.name == "steps_per_wingbeat")))
r = simulate_fmu(fmu, fmi_type="CoSimulation", start_values=dict(trim, step_size=T / n),
                 stop_time=T, output_interval=T / n,
                 output=states + ["mean_positive_power", "cost_of_transport"])
first, last = r[0], r[-1]
check(abs(last["time"] - T) < 1e-12, f"one wingbeat simulated (t = {last['time']:.9f} s, T = {T:.9f} s, {n} steps)")
for name in ["z", "pitch", "vx", "vz", "pitch_rate"]:
    d = abs(last[name] - first[name])
    check(d < 1e-6, f"periodic {name}: start {first[name]:.12f}, after one wingbeat {last[name]:.12f} (|Δ| = {d:.2e} < 1e-6)")
u = (last["x"] - first["x"]) / (last["time"] - first["time"])
check(abs(u - 5.0) < 1e-4, f"mean forward speed over the first wingbeat {u:.8f} m/s")
check(last["mean_positive_power"] > 0 and last["cost_of_transport"] > 0,
      f"mean P+ {last['mean_positive_power']:.4f} W, COT {last['cost_of_transport']:.4f} after one wingbeat")

# Model exchange on the trim: FMPy's CVode over one wingbeat stays near the orbit.
r = simulate_fmu(fmu, fmi_type="ModelExchange", start_values=trim, stop_time=T, output_interval=T / 100,
                 relative_tolerance=1e-8, output=states)
u = (r["x"][-1] - r["x"][0]) / (r["time"][-1] - r["time"][0])
check(abs(u - 5.0) < 1e-3, f"ME (CVode) mean forward speed over the first wingbeat {u:.6f} m/s")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all FMPy checks passed")
