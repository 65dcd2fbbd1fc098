//! The 44 C functions of FMI 2.0 that BatWingAutopilot.fmu exports: the framework's, for
//! the autopilot's model (`batwing_autopilot::fmu::Sim`).

use batwing_autopilot::fmu::Sim;

batwing_fmi::export_fmi2!(Sim);
