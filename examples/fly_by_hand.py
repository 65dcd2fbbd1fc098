"""Flies BatWing.fmu with BatWingAutopilot.fmu wired by hand through FMPy, for hosts without
SSP: both FMUs in Co-Simulation, a fixed communication step, the plant's state fed to the
autopilot and the autopilot's command fed back to the plant at every communication point.

    python examples/fly_by_hand.py BatWing.fmu BatWingAutopilot.fmu design.json \
        --stop 10 --step 0.001 --csv flight.csv [--open-loop] \
        [--gust-vz 1.0 --gust-start 2.0 --gust-duration 0.1] \
        [--pitch-moment 0.001 --moment-start 2.0 --moment-duration 0.02]

design.json is what `batwing autopilot design` writes; its trim case and model parameters
set the plant (which trims itself at initialisation, start_on_trim), its law the autopilot.
The CSV has one row per communication point: t, x, z, pitch, vx, vz, pitch_rate, phase,
frequency, pitch_offset, pitch_phase.
"""

import argparse
import csv
import json
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STATE = ["pitch", "vx", "vz", "pitch_rate", "z"]
COMMAND = ["frequency", "pitch_offset", "pitch_phase", "twist_ratio", "fold_amplitude"]


def open_fmu(path, name):
    md = read_model_description(path)
    where = extract(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=where,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return fmu, vr, where


def law_parameters(design):
    """The autopilot's parameters from the design's law (names as in its variable table):
    M, and for each phase interval k its state gains, held-command gains, orbit state and
    rates (no suffix for k = 0)."""
    law = design["law"]
    inputs = ["frequency", "pitch_offset", "pitch_phase"]
    p = {"intervals": float(law["intervals"])}
    for k in range(len(law["gain"])):
        n = str(k) if k else ""
        for j, u in enumerate(inputs):
            for i, s in enumerate(STATE):
                p[f"gain{n}_{u}_{s}"] = law["gain"][k][j][i]
            for i, v in enumerate(inputs):
                p[f"held_gain{n}_{u}_{v}"] = law["held_gain"][k][j][i]
        for i, s in enumerate(STATE):
            p[f"trim{n}_{s}"] = law["trim_state"][k][i]
            p[f"trim_rate{n}_{s}"] = law["trim_rate"][k][i]
    for j, u in enumerate(inputs):
        p[f"trim_{u}"] = law["trim_input"][j]
        p[f"authority_{u}"] = law["authority"][j]
    p["trim_twist_ratio"] = design["case"]["twist_ratio"]
    p["trim_fold_amplitude"] = design["case"]["fold_amplitude"]
    return p


def phase_name(vr):
    """The plant's wingbeat phase: the `wingbeat_phase` output, else the `phase` state."""
    return "wingbeat_phase" if "wingbeat_phase" in vr else "phase"


def disturbance(args, t):
    """The plant's disturbance inputs at time t: (name, value) pairs."""
    gust = args.gust_vz if args.gust_start <= t < args.gust_start + args.gust_duration else 0.0
    on = args.moment_start <= t < args.moment_start + args.moment_duration
    return [("gust_vz", gust), ("external_pitch_moment", args.pitch_moment if on else 0.0)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("plant")
    ap.add_argument("autopilot")
    ap.add_argument("design")
    ap.add_argument("--stop", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--open-loop", action="store_true", help="hold the trim command; no autopilot")
    ap.add_argument("--gust-vz", type=float, default=0.0, help="vertical gust, m/s")
    ap.add_argument("--gust-start", type=float, default=0.0)
    ap.add_argument("--gust-duration", type=float, default=0.0)
    ap.add_argument("--pitch-moment", type=float, default=0.0, help="external pitch moment, N m")
    ap.add_argument("--moment-start", type=float, default=0.0)
    ap.add_argument("--moment-duration", type=float, default=0.0)
    args = ap.parse_args()
    with open(args.design) as f:
        design = json.load(f)
    case = design["case"]

    plant, pvr, pdir = open_fmu(args.plant, "plant")
    plant.instantiate()
    plant.setupExperiment(startTime=0.0)
    plant.enterInitializationMode()
    plant.setBoolean([pvr["start_on_trim"]], [True])
    plant.setReal([pvr["trim_speed"], pvr["trim_twist"], pvr["trim_fold"]],
                  [case["speed"], case["twist_ratio"], case["fold_amplitude"]])
    plant.exitInitializationMode()
    disturbed = args.gust_duration > 0 or args.moment_duration > 0
    if disturbed and "gust_vz" not in pvr:
        sys.exit("this BatWing.fmu has no disturbance inputs (gust_vz, external_pitch_moment)")

    pilot = None
    if not args.open_loop:
        pilot, avr, adir = open_fmu(args.autopilot, "autopilot")
        pilot.instantiate()
        pilot.setupExperiment(startTime=0.0)
        pilot.enterInitializationMode()
        params = law_parameters(design)
        pilot.setReal([avr[k] for k in params], list(params.values()))
        pilot.exitInitializationMode()

    phase = phase_name(pvr)
    plant_out = [pvr[n] for n in STATE] + [pvr[phase]]
    logged = ["x", "z", "pitch", "vx", "vz", "pitch_rate", phase, "frequency", "pitch_offset", "pitch_phase"]
    log_vr = [pvr[n] for n in logged]
    rows = []
    n = int(round(args.stop / args.step))
    t = 0.0
    for k in range(n + 1):
        t = k * args.step
        if pilot is not None:
            pilot.setReal([avr[n_] for n_ in STATE + ["wingbeat_phase"]], plant.getReal(plant_out))
            plant.setReal([pvr[c] for c in COMMAND], pilot.getReal([avr[c] for c in COMMAND]))
        if disturbed:
            d = disturbance(args, t)
            plant.setReal([pvr[name] for name, _ in d], [v for _, v in d])
        rows.append([t] + plant.getReal(log_vr))
        if k == n:
            break
        if pilot is not None:
            pilot.doStep(currentCommunicationPoint=t, communicationStepSize=args.step)
        plant.doStep(currentCommunicationPoint=t, communicationStepSize=args.step)

    with open(args.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t"] + logged[:6] + ["phase"] + logged[7:])
        w.writerows(rows)
    for fmu, where in [(plant, pdir)] + ([(pilot, adir)] if pilot is not None else []):
        fmu.terminate()
        fmu.freeInstance()
        shutil.rmtree(where, ignore_errors=True)
    print(f"flew {args.stop} s in {n} steps of {args.step} s; wrote {args.csv}")


if __name__ == "__main__":
    main()
