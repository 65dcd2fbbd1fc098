"""FMPy checks of BatWing3.fmu (FMI 3.0) against BatWing.fmu (FMI 2.0): validate, CS and ME
for 1 s from the trimmed start, the same outputs on the same schedule, the arrays.

Usage: python fmu3_check.py BatWing3.fmu BatWing.fmu   (exit status 0 = all checks passed)
"""
import atexit
import math
import shutil
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu, extract
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

fmu3, fmu2 = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


problems = validate_fmu(fmu3)
check(problems == [], f"fmpy validate: {problems or 'no problems'}")
md3, md2 = read_model_description(fmu3), read_model_description(fmu2)
check(md3.fmiVersion == "3.0" and md3.coSimulation is not None and md3.modelExchange is not None,
      "FMI 3.0, CS and ME interfaces declared")
by3 = {v.name: v for v in md3.modelVariables}


def unit3(w):
    """A variable's unit: its own, or its declared type's (BatWing3.fmu declares units there)."""
    return w.unit or (w.declaredType.unit if w.declaredType else None)


for v in md2.modelVariables:
    w = by3.get(v.name)
    check(w is not None and unit3(w) == v.unit and w.causality in (v.causality, "structuralParameter"),
          f"FMI 2.0 scalar {v.name} kept (unit {v.unit}, causality {w.causality if w else None})")

trim = {"start_on_trim": True, "trim_speed": 5.0, "trim_twist": 1.0, "trim_fold": math.radians(45.0)}
outputs = [v.name for v in md2.modelVariables if v.causality == "output"]
for fmi_type in ["CoSimulation", "ModelExchange"]:
    opts = dict(fmi_type=fmi_type, start_values=trim, stop_time=1.0, output_interval=1e-3,
                output=outputs)
    if fmi_type == "ModelExchange":
        opts.update(solver="Euler", step_size=1e-4)
    r3 = simulate_fmu(fmu3, **opts)
    r2 = simulate_fmu(fmu2, **opts)
    finite = all(np.all(np.isfinite(r3[n])) for n in r3.dtype.names)
    check(finite and len(r3) >= 1000 and abs(r3["time"][-1] - 1.0) < 1e-9,
          f"{fmi_type}: 1 s from the trimmed start, {len(r3)} rows, all finite")
    check(r3["x"][-1] > 4.0, f"{fmi_type}: flies forward on the trim (X = {r3['x'][-1]:.4f} m after 1 s)")
    worst, where = 0.0, ""
    for n in outputs:
        scale = max(1.0, float(np.max(np.abs(r2[n]))))
        d = float(np.max(np.abs(r3[n] - r2[n]))) / scale
        if d >= worst:
            worst, where = d, n
    check(len(r3) == len(r2) and worst <= 1e-12,
          f"{fmi_type}: BatWing3.fmu = BatWing.fmu on every output to {worst:.1e} (worst {where})")

# The arrays through FMPy's FMI 3.0 API: one array per blade element, consistent with the
# scalar segments at 1/4 and 3/4 semispan and with the stations of the geometry.
d = extract(fmu3)
# The unpacked FMU goes when the script ends, however it ends.
atexit.register(shutil.rmtree, d, True)
vr = {v.name: v.valueReference for v in md3.modelVariables}
s = FMU3Slave(guid=md3.guid, unzipDirectory=d, modelIdentifier=md3.coSimulation.modelIdentifier,
              instanceName="arrays")
s.instantiate()
n = 12
s.setUInt64([vr["segments"]], [n])
s.setBoolean([vr["start_on_trim"]], [True])
s.enterInitializationMode(startTime=0.0)
s.exitInitializationMode()
for _ in range(37):
    s.doStep(s.getFloat64([vr["time"]])[0], 1e-3)
lift = s.getFloat64([vr["segment_lift"]], nValues=n)
thrust = s.getFloat64([vr["segment_thrust"]], nValues=n)
aoa = s.getFloat64([vr["segment_aoa"]], nValues=n)
station = s.getFloat64([vr["segment_station"]], nValues=n)
q, tq = int(0.25 * n), int(0.75 * n)
scal = s.getFloat64([vr[k] for k in ["lift_quarter", "thrust_quarter", "aoa_quarter", "lift_three_quarter",
                                      "thrust_three_quarter", "aoa_three_quarter", "span"]])
check(len(lift) == n and all(np.isfinite(lift)), f"segment_lift has {len(lift)} = segments elements")
check([lift[q], thrust[q], aoa[q], lift[tq], thrust[tq], aoa[tq]] == list(scal[:6]),
      "the arrays' elements at 1/4 and 3/4 semispan are the scalar outputs exactly")
R = scal[6] / 2
check(max(abs(station[i] - (i + 0.5) * R / n) for i in range(n)) < 1e-15, f"stations (i + 1/2) R/N, R = {R} m")
s.terminate()
s.freeInstance()

if failures:
    print(f"{len(failures)} FMI 3.0 checks failed")
    sys.exit(1)
print("all FMI 3.0 checks passed")
