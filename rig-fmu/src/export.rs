//! The 44 C functions of FMI 2.0 that BatWingRig.fmu exports: the framework's, for the
//! rig's model (`batwing_rig_hil::Sim`).

use batwing_rig_hil::Sim;

batwing_fmi::export_fmi2!(Sim);
