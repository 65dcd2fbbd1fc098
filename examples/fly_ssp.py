"""Flies the closed-loop SSP that `batwing ssp build` writes with FMPy's SSP runner
(fmpy.ssp.simulate_ssp: fixed-step Jacobi co-simulation of the FMUs' Co-Simulation
interfaces) and writes the flight as CSV (the columns of fly_by_hand.py).

    python examples/fly_ssp.py BatWingClosedLoop.ssp --stop 10 --step 0.001 --csv flight.csv \
        [--gust-vz 1.0 --gust-start 2.0 --gust-duration 0.1] \
        [--pitch-moment 0.001 --moment-start 2.0 --moment-duration 0.02]

FMPy reads the parameter set of a binding but does not apply it by itself: the script passes
the package's resources/trim.ssv as simulate_ssp's parameter_set. FMPy 0.3 also starts every
connection at 0.0, so the plant would fly its first step at f = 0 with a flat, unfolded wing:
the script has its inputs start at the values their sources hold after initialisation, as
the SSP's connections say (see start_connections_from_sources).
"""

import argparse
import csv

import fmpy.ssp.simulation as runner
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv


def start_connections_from_sources(ssd):
    """Makes FMPy's first step read each connected input from its source component's value
    after initialisation (FMPy otherwise gives every connection 0.0 until the first step
    is over). Connections from the system's own inputs keep FMPy's handling."""
    sources = {(c.endElement, c.endConnector): (c.startElement, c.startConnector)
               for c in ssd.system.connections if c.startElement}
    components = {}
    instantiate, do_step = runner.instantiate_fmu, runner.do_step

    def instantiate_fmu(component, *args, **kwargs):
        instantiate(component, *args, **kwargs)
        components[component.name] = component

    def first_do_step(component, time, step_size):
        if not getattr(component, "started", False):
            component.started = True
            for c in component.connectors:
                source = sources.get((component.name, c.name))
                if c.kind == "input" and source is not None:
                    c.value = runner.get_value(components[source[0]], source[1])
        do_step(component, time, step_size)

    runner.instantiate_fmu, runner.do_step = instantiate_fmu, first_do_step


def window(value, start, duration):
    """A pulse of `value` from `start` for `duration` s, as a function of time."""
    return lambda t: value if start <= t < start + duration else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp")
    ap.add_argument("--stop", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--gust-vz", type=float, default=0.0)
    ap.add_argument("--gust-start", type=float, default=0.0)
    ap.add_argument("--gust-duration", type=float, default=0.0)
    ap.add_argument("--pitch-moment", type=float, default=0.0)
    ap.add_argument("--moment-start", type=float, default=0.0)
    ap.add_argument("--moment-duration", type=float, default=0.0)
    args = ap.parse_args()
    ssd = read_ssd(args.ssp)  # validates SystemStructure.ssd against the SSP 1.0 schema
    system_inputs = {c.name for c in ssd.system.connectors if c.kind == "input"}
    inputs = {}
    if args.gust_duration > 0:
        inputs["gust_vz"] = window(args.gust_vz, args.gust_start, args.gust_duration)
    if args.moment_duration > 0:
        inputs["external_pitch_moment"] = window(args.pitch_moment, args.moment_start, args.moment_duration)
    missing = set(inputs) - system_inputs
    if missing:
        raise SystemExit(f"the system has no inputs {sorted(missing)} (its plant lacks them)")
    parameters = read_ssv(args.ssp, "resources/trim.ssv")
    start_connections_from_sources(ssd)
    result = simulate_ssp(args.ssp, stop_time=args.stop, step_size=args.step,
                          parameter_set=parameters, input=inputs)
    names = result.dtype.names
    phase = "plant.wingbeat_phase" if "plant.wingbeat_phase" in names else "plant.phase"
    columns = ["time", "plant.x", "plant.z", "plant.pitch", "plant.vx", "plant.vz", "plant.pitch_rate",
               phase, "autopilot.frequency", "autopilot.pitch_offset", "autopilot.pitch_phase"]
    with open(args.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "x", "z", "pitch", "vx", "vz", "pitch_rate", "phase",
                    "frequency", "pitch_offset", "pitch_phase"])
        for row in result:
            # FMPy records each row at the start of its step with the values after it.
            w.writerow([float(row["time"]) + args.step] + [float(row[c]) for c in columns[1:]])
    print(f"flew {args.ssp} for {args.stop} s in steps of {args.step} s; wrote {args.csv}")


if __name__ == "__main__":
    main()
