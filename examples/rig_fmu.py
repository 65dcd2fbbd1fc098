"""Flies BatWingRig.fmu (the rig behind FMI) and, side by side, the clamped BatWing.fmu,
through FMPy's FMU2Slave: one host loop drives either FMU, since the two share the input
names and the outputs of the same quantities.

    python examples/rig_fmu.py fly BatWingRig.fmu --rig-id rig1 --port 7448 --step 0.001 \
        --stop 10 --frequency 9 [--kill-pid PID --kill-at 2] [--free-at 2] \
        [--terminate-at 2 --hold 3] [--rtf 1]
    python examples/rig_fmu.py strings BatWingRig.fmu --rig-id nosuch --port 7448
    python examples/rig_fmu.py side BatWing.fmu BatWingRig.fmu --port 7448 \
        --trim trim.json --fold-step 0.4 --step-at 4 --stop 8 --weight W --out DIR

`fly` prints one JSON line: the steps run, the measured crank frequency (the unwrapped
wingbeat_phase's slope), each DoStep's wall time (p50, p99), and, when a step failed, its
message from the FMU's logger and how long after the kill it came. --free-at frees the
instance mid-flight without fmi2Terminate; --terminate-at calls fmi2Terminate mid-flight,
waits --hold seconds, then frees the instance. It also prints {"flying": true} once the
first step has returned, for a caller that acts on the rig during the flight.

`strings` shows the String parameters at work: it reads rig_id's start value, refuses
fmi2SetString on a Real's value reference, sets rig_id, and initialises with it, printing
what each call returned and what the logger said.

`side` runs the schedule (the trimmed command of trim.json, then the fold amplitude stepped
to --fold-step at --step-at) through both FMUs, writes side_by_side.csv and
side_by_side.svg (the balance forces and the power of both on shared time axes, BatWing.fmu's
lift and thrust times --weight to be in N), and prints one JSON line with both FMUs' means
over whole wingbeats of the trimmed segment.

The rig id, Zenoh file and key file are the FMU's String parameters rig_id, zenoh_config
and rig_key (--rig-id, --zenoh-config, --key; docs/rig_fmu.md).
"""

import argparse
import atexit
import csv
import json
import math
import os
import shutil
import signal
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy import calloc, free

COMMAND = ["frequency", "pitch_phase", "pitch_offset", "twist_ratio", "fold_amplitude"]


class Fmu:
    """One Co-Simulation instance through FMU2Slave, with its logger's messages kept."""

    def __init__(self, path, name, params):
        md = read_model_description(path)
        self.where = extract(path)
        # The unpacked FMU goes when the script ends, however it ends short of a kill.
        atexit.register(shutil.rmtree, self.where, True)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.where,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.messages = []

        def log(env, instance, status, category, message):
            # The FMU passes its text as the format, with no arguments ("%" written "%%").
            self.messages.append(message.replace(b"%%", b"%").decode("utf-8", "replace"))

        cb = fmi2CallbackFunctions()
        self._log = fmi2CallbackLoggerTYPE(log)
        cb.logger = self._log
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks = cb
        self.fmu.instantiate(callbacks=cb, loggingOn=False)
        self.fmu.setupExperiment(startTime=0.0)
        self.set(params)

    def set(self, values):
        for k, v in values.items():
            if self.types[k] == "Integer":
                self.fmu.setInteger([self.vr[k]], [int(v)])
            elif self.types[k] == "String":
                self.fmu.setString([self.vr[k]], [str(v)])
            else:
                self.fmu.setReal([self.vr[k]], [float(v)])

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def start(self):
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def close(self, terminate=True):
        if terminate:
            self.fmu.terminate()
        self.fmu.freeInstance()


def link_params(args):
    """The rig FMU's link parameters from the command line (String parameters included)."""
    p = {"rig_id": args.rig_id, "rig_port": args.port, "watchdog_period": args.watchdog,
         "connect_timeout": args.connect_timeout}
    if args.zenoh_config:
        p["zenoh_config"] = args.zenoh_config
    if args.key:
        p["rig_key"] = args.key
    return p


def fly(args):
    params = dict(link_params(args), real_time_factor=args.rtf, frequency=args.frequency)
    f = Fmu(args.fmu, "rig", params)
    try:
        f.start()
    except Exception as e:
        print(json.dumps({"error": str(e), "messages": f.messages[-3:], "steps": 0}))
        return
    n = int(round(args.stop / args.step))
    walls, t, unwrapped, last = [], 0.0, 0.0, None
    rate_sum, result = 0.0, {}
    kill_wall = None
    try:
        for k in range(n):
            if args.kill_pid and kill_wall is None and t >= args.kill_at:
                os.kill(args.kill_pid, signal.SIGKILL)
                kill_wall = time.monotonic()
            if args.free_at is not None and t >= args.free_at:
                f.close(terminate=False)
                result["freed_at"] = t
                break
            if args.terminate_at is not None and t >= args.terminate_at:
                f.fmu.terminate()
                result["terminated_at"] = t
                result["rig_state_after_terminate"] = int(f.get(["rig_state"])[0])
                time.sleep(args.hold)
                f.fmu.freeInstance()
                break
            w0 = time.perf_counter()
            f.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=args.step)
            walls.append(time.perf_counter() - w0)
            if k == 0:
                print(json.dumps({"flying": True}), flush=True)
            t = (k + 1) * args.step
            phase, rate = f.get(["wingbeat_phase", "crank_rate"])
            if last is not None:
                d = phase - last
                unwrapped += d - 2 * math.pi * round(d / (2 * math.pi))
            last = phase
            rate_sum += rate
    except Exception as e:
        result["error"] = str(e)
        result["error_at"] = t
        result["messages"] = f.messages[-3:]
        result["rig_fault"] = int(f.get(["rig_fault"])[0])
        if kill_wall is not None:
            result["after_kill"] = time.monotonic() - kill_wall
    steps = len(walls)
    walls.sort()
    result.update({
        "steps": steps,
        "time": t,
        "measured_frequency_hz": unwrapped / (2 * math.pi * max(t - args.step, 1e-9)),
        "mean_crank_rate_hz": rate_sum / max(steps, 1) / (2 * math.pi),
        "wall_p50": walls[steps // 2] if steps else None,
        "wall_p99": walls[min(steps - 1, int(0.99 * steps))] if steps else None,
        "wall_max": walls[-1] if steps else None,
    })
    if not {"error", "freed_at", "terminated_at"} & result.keys():
        result["rig_state"] = int(f.get(["rig_state"])[0])
        result["telemetry_gaps"] = int(f.get(["telemetry_gaps"])[0])
        f.close()
    print(json.dumps(result))


def schedule(trim, fold_step, step_at, t):
    """The command at time t: the trim, then the fold amplitude stepped."""
    c = {k: trim[k] for k in COMMAND}
    if t >= step_at:
        c["fold_amplitude"] = fold_step
    return c


def run(fmu, trim, args, outputs):
    """Flies `fmu` through the schedule; returns rows (t, outputs...)."""
    fmu.set(schedule(trim, args.fold_step, args.step_at, 0.0))
    fmu.start()
    rows, n = [], int(round(args.stop / args.step))
    for k in range(n):
        t = k * args.step
        fmu.set(schedule(trim, args.fold_step, args.step_at, t))
        fmu.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=args.step)
        rows.append([t + args.step] + list(fmu.get(outputs)))
    fmu.close()
    return rows


def wingbeat_means(rows, cols, f, t0, t1):
    """Means of columns `cols` (indices) over whole wingbeats of 1/f in [t0, t1]."""
    n = int((t1 - t0) * f)
    end = t0 + n / f
    sel = [r for r in rows if t0 < r[0] <= end + 1e-12]
    return [sum(r[c] for r in sel) / len(sel) for c in cols]


def svg(path, series, t_max):
    """A figure of stacked panels on one time axis: series = [(title, [(label, colour, pts)])]."""
    w, h, pad = 900, 220, 50
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h * len(series)}" '
           'font-family="sans-serif" font-size="12">']
    for p, (title, lines) in enumerate(series):
        y0 = p * h
        vals = [v for _, _, pts in lines for _, v in pts]
        lo, hi = min(vals), max(vals)
        hi = hi if hi > lo else lo + 1
        sx = lambda t: pad + (w - 2 * pad) * t / t_max
        sy = lambda v: y0 + h - pad + (-(h - 2 * pad)) * (v - lo) / (hi - lo)
        out.append(f'<rect x="{pad}" y="{y0 + pad}" width="{w - 2 * pad}" height="{h - 2 * pad}" '
                   'fill="none" stroke="black"/>')
        out.append(f'<text x="{pad}" y="{y0 + pad - 8}">{title}</text>')
        out.append(f'<text x="5" y="{y0 + pad + 4}">{hi:.3g}</text>')
        out.append(f'<text x="5" y="{y0 + h - pad}">{lo:.3g}</text>')
        for i, (label, colour, pts) in enumerate(lines):
            d = " ".join(f"{sx(t):.1f},{sy(v):.1f}" for t, v in pts)
            out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1" points="{d}"/>')
            out.append(f'<text x="{w - pad - 260 + 130 * i}" y="{y0 + pad - 8}" '
                       f'fill="{colour}">{label}</text>')
        out.append(f'<text x="{w - pad - 30}" y="{y0 + h - pad + 16}">t, s</text>')
    out.append("</svg>")
    with open(path, "w") as fh:
        fh.write("\n".join(out))


def side(args):
    trim = json.load(open(args.trim))
    model = Fmu(args.model, "model", {"body_mode": 1, "wind_speed": args.wind})
    m_rows = run(model, trim, args, ["lift", "thrust", "power", "wingbeat_phase"])
    rig = Fmu(args.rig, "rig", link_params(args))
    r_rows = run(rig, trim, args, ["balance_force_z", "balance_force_x", "power",
                                   "wingbeat_phase", "crank_rate"])
    W = args.weight
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "side_by_side.csv"), "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(["t", "model_lift_n", "model_thrust_n", "model_power", "rig_balance_z",
                     "rig_balance_x", "rig_power"])
        for m, r in zip(m_rows, r_rows):
            wr.writerow([m[0], m[1] * W, m[2] * W, m[3], r[1], r[2], r[3]])
    f = trim["frequency"]
    lift, thrust = wingbeat_means(m_rows, [1, 2], f, 1.0, args.step_at)
    mp = [[r[0], max(r[3], 0.0)] for r in m_rows]
    rp = [[r[0], max(r[3], 0.0)] for r in r_rows]
    (m_power,) = wingbeat_means(mp, [1], f, 1.0, args.step_at)
    (r_power,) = wingbeat_means(rp, [1], f, 1.0, args.step_at)
    bz, bx, rate = wingbeat_means(r_rows, [1, 2, 5], f, 1.0, args.step_at)
    after = wingbeat_means(m_rows, [1], f, args.step_at + 1.0, args.stop)[0]
    r_after = wingbeat_means(r_rows, [1], f, args.step_at + 1.0, args.stop)[0]
    pts = lambda rows, c, k=1.0: [(r[0], r[c] * k) for r in rows[::5]]
    svg(os.path.join(args.out, "side_by_side.svg"), [
        ("vertical force, N", [("BatWing.fmu lift", "#1f77b4", pts(m_rows, 1, W)),
                               ("BatWingRig.fmu balance Fz", "#d62728", pts(r_rows, 1))]),
        ("horizontal force, N", [("BatWing.fmu thrust", "#1f77b4", pts(m_rows, 2, W)),
                                 ("BatWingRig.fmu balance Fx", "#d62728", pts(r_rows, 2))]),
        ("power, W", [("BatWing.fmu", "#1f77b4", pts(m_rows, 3)),
                      ("BatWingRig.fmu", "#d62728", pts(r_rows, 3))]),
    ], args.stop)
    print(json.dumps({
        "model": {"mean_lift": lift * W, "mean_thrust": thrust * W,
                  "mean_positive_power": m_power, "mean_lift_after_step": after * W},
        "rig": {"mean_lift": bz, "mean_thrust": bx, "mean_positive_power": r_power,
                "frequency_hz": rate / (2 * math.pi), "mean_lift_after_step": r_after},
        "rows": len(r_rows),
    }))


def strings(args):
    """The String parameters through FMPy, in initialisation mode: rig_id's start, a refused
    setString on a Real's value reference, rig_id set, and the initialisation with it."""
    f = Fmu(args.fmu, "rig", {})
    f.fmu.enterInitializationMode()  # FMI 2.0 reads no variable before it
    out = {"start_rig_id": f.fmu.getString([f.vr["rig_id"]])[0].decode()}
    try:
        f.fmu.setString([f.vr["rig_port"]], ["7448"])
        out["set_string_on_real"] = "accepted"
    except Exception as e:
        out["set_string_on_real"] = str(e)
        out["set_string_on_real_said"] = f.messages[-1:]
    f.set(link_params(args))
    out["rig_id"] = f.fmu.getString([f.vr["rig_id"]])[0].decode()
    try:
        f.fmu.exitInitializationMode()
        out["initialised"] = True
        f.close()
    except Exception as e:
        out["initialised"] = False
        out["error"] = str(e)
        out["messages"] = f.messages[-2:]
        f.fmu.freeInstance()
    print(json.dumps(out))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("fly")
    a.add_argument("fmu")
    a.add_argument("--frequency", type=float, default=9.0)
    a.add_argument("--kill-pid", type=int)
    a.add_argument("--kill-at", type=float, default=2.0)
    a.add_argument("--free-at", type=float)
    a.add_argument("--terminate-at", type=float)
    a.add_argument("--hold", type=float, default=3.0)
    a.add_argument("--rtf", type=float, default=1.0)
    b = sub.add_parser("side")
    b.add_argument("model")
    b.add_argument("rig")
    b.add_argument("--trim", required=True)
    b.add_argument("--fold-step", type=float, default=0.4)
    b.add_argument("--step-at", type=float, default=4.0)
    b.add_argument("--weight", type=float, required=True)
    b.add_argument("--wind", type=float, default=5.0)
    b.add_argument("--out", required=True)
    c = sub.add_parser("strings")
    c.add_argument("fmu")
    for p in (a, b, c):
        p.add_argument("--rig-id", default="rig1")
        p.add_argument("--zenoh-config", default="")
        p.add_argument("--key", default="")
        p.add_argument("--connect-timeout", type=float, default=20.0)
        p.add_argument("--port", type=int, default=7448)
        p.add_argument("--step", type=float, default=1e-3)
        p.add_argument("--stop", type=float, default=10.0)
        p.add_argument("--watchdog", type=float, default=0.5)
    args = ap.parse_args()
    {"fly": fly, "side": side, "strings": strings}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
