"""Plays a logged rig flight back through BatWing.fmu's clamped body and compares the
model's loads with the rig's balance, per wingbeat.

    batwing log export run.mcap --fmi-input inputs.csv --csv run > playback.json
    python examples/playback.py BatWing.fmu inputs.csv playback.json run/telemetry.csv model.csv

inputs.csv is the FMPy input file that `batwing log export --fmi-input` wrote (time and
BatWing.fmu's kinematic inputs), playback.json the JSON line it printed (time 0 and the
parameters to set: pitch_amplitude, flap_amplitude, wind_speed), telemetry.csv the logged
telemetry that `--csv` wrote. The FMU runs in Co-Simulation at 1 ms steps with
body_mode = 1 (the body clamped on the balance at the rig's wind speed), the inputs as
recorded. Writes model.csv (time, the FMU's inputs as it received them, lift and thrust in
N) and prints one JSON line: the mean vertical and horizontal force over each wingbeat of
the model and of the rig (the rig's revolutions closed at its crank angle's wraps), both
on the bridge's clock in s since time 0.
"""
import csv
import json
import math
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv

INPUTS = ["frequency", "pitch_phase", "pitch_offset", "twist_ratio", "fold_amplitude"]
UNITS = {"frequency": "Hz", "pitch_phase": "rad", "pitch_offset": "rad",
         "twist_ratio": None, "fold_amplitude": "rad"}


def check_inputs(fmu, columns):
    """Every column after time is an input of the FMU, in the unit the export says."""
    md = read_model_description(fmu)
    variables = {v.name: v for v in md.modelVariables}
    assert list(columns) == ["time"] + INPUTS, columns
    for name in INPUTS:
        v = variables[name]
        assert v.causality == "input", (name, v.causality)
        assert v.unit == UNITS[name], (name, v.unit)
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None
             and v.name in ("total_mass", "gravity")}
    return start["total_mass"] * start["gravity"]


def wingbeat_means(t, phase, fz, fx):
    """(t_mid, mean fz, mean fx) of each whole wingbeat, split where the phase wraps."""
    wraps = np.nonzero(np.diff(phase) < -math.pi)[0] + 1
    out = []
    for a, b in zip(wraps[:-1], wraps[1:]):
        out.append((float(0.5 * (t[a] + t[b - 1])), float(fz[a:b].mean()),
                    float(fx[a:b].mean())))
    return out


def main():
    fmu, inputs_csv, summary_json, telemetry_csv, out_csv = sys.argv[1:6]
    with open(summary_json) as f:
        summary = json.loads(f.read().strip().splitlines()[-1])
    signal = read_csv(inputs_csv)
    weight = check_inputs(fmu, signal.dtype.names)
    p = summary["parameters"]
    stop = float(signal["time"][-1])
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=stop,
        step_size=1e-3,
        output_interval=1e-3,
        start_values={"body_mode": 1, "wind_speed": p["wind_speed"],
                      "flap_amplitude": p["flap_amplitude"],
                      "pitch_amplitude": p["pitch_amplitude"], "step_size": 1e-3},
        input=signal,
        output=INPUTS + ["lift", "thrust", "wingbeat_phase"],
    )
    t = result["time"]
    lift = result["lift"] * weight
    thrust = result["thrust"] * weight
    with open(out_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + INPUTS + ["lift_n", "thrust_n"])
        for i in range(len(t)):
            w.writerow([repr(float(t[i]))] + [repr(float(result[n][i])) for n in INPUTS]
                       + [repr(float(lift[i])), repr(float(thrust[i]))])
    model = wingbeat_means(t, result["wingbeat_phase"], lift, thrust)

    t0 = summary["t0_ns"]
    rows = list(csv.DictReader(open(telemetry_csv)))
    mt = np.array([(int(r["publish_time_ns"]) - t0) * 1e-9 for r in rows])
    keep = mt >= 0
    rig = wingbeat_means(
        mt[keep],
        np.array([float(r["crank_angle"]) for r in rows])[keep],
        np.array([float(r["balance.fz"]) for r in rows])[keep],
        np.array([float(r["balance.fx"]) for r in rows])[keep],
    )
    print(json.dumps({"weight_n": weight, "stop_time": stop, "model": model, "rig": rig}))


main()
