"""BatWingAutopilot.fmu through FMPy's C calls: refusals of bad values (fmi2Error, never a
crash), and one wingbeat start acted on in Co-Simulation and in Model Exchange."""

import atexit
import math
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave

path = sys.argv[1]
md = read_model_description(path)
vr = {v.name: v.valueReference for v in md.modelVariables}
where = extract(path)
# The unpacked FMU goes when the script ends, however it ends.
atexit.register(shutil.rmtree, where, True)


def refused(call, what):
    try:
        call()
    except Exception:
        print(f"refused: {what}")
        return
    raise SystemExit(f"not refused: {what}")


def instance(cls, name):
    fmu = cls(guid=md.guid, unzipDirectory=where, modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    return fmu


cs = instance(FMU2Slave, "cs")
refused(lambda: cs.setReal([vr["gain_frequency_pitch"]], [math.nan]), "a NaN gain")
refused(lambda: cs.setReal([vr["authority_frequency"]], [-1.0]), "a negative authority")
refused(lambda: cs.setReal([vr["trim_frequency"]], [0.0]), "a zero trim frequency")
cs.setReal([vr["gain_frequency_pitch"], vr["trim_frequency"], vr["trim_pitch"]], [10.0, 9.0, 0.3])
cs.enterInitializationMode()
cs.exitInitializationMode()
refused(lambda: cs.setReal([vr["gain_frequency_pitch"]], [1.0]), "a parameter after initialisation")
refused(lambda: cs.setReal([vr["pitch"]], [math.inf]), "an infinite input")
refused(lambda: cs.setReal([vr["frequency"]], [1.0]), "setting an output")
refused(lambda: cs.deSerializeFMUstate(b"not a state at all"), "a garbage FMU state")
state = cs.serializeFMUstate(cs.getFMUstate())
# The plant's phase runs up to just below 2π, then wraps: one wingbeat start, at pitch 0.31.
t = 0.0
for phase in [0.0, 3.0, 6.2, 0.05]:
    cs.setReal([vr["wingbeat_phase"], vr["pitch"]], [phase, 0.31])
    cs.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
    t += 1e-3
f, updates = cs.getReal([vr["frequency"], vr["updates"]])
assert updates == 1.0, updates
# u = u* − K (s − s*), s taken back to the crossing by ds*/dt (0 here): 9 − 10·0.01.
assert abs(f - (9.0 - 10.0 * 0.01)) < 1e-9, f
cs.setFMUstate(cs.deSerializeFMUstate(state))
assert cs.getReal([vr["updates"]])[0] == 0.0
cs.terminate()
cs.freeInstance()
print("CS: one wingbeat start acted on; saved state restored")

me = instance(FMU2Model, "me")
me.setReal([vr["gain_frequency_pitch"], vr["trim_frequency"], vr["trim_pitch"]], [10.0, 9.0, 0.3])
me.enterInitializationMode()
me.exitInitializationMode()
me.enterContinuousTimeMode()
for k, phase in enumerate([0.0, 6.2, 6.3]):  # an unwrapped phase crossing 2π
    me.setTime(k * 1e-3)
    me.setReal([vr["wingbeat_phase"], vr["pitch"]], [phase, 0.29])
    me.completedIntegratorStep()
f, updates = me.getReal([vr["frequency"], vr["updates"]])
assert updates == 1.0 and abs(f - 9.1) < 1e-9, (f, updates)
me.terminate()
me.freeInstance()
print("ME: one wingbeat start acted on at fmi2CompletedIntegratorStep")
print("all autopilot checks passed")
