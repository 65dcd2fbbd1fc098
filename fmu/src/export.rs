//! The 44 C functions of FMI 2.0 that BatWing.fmu exports: the framework's, for [`Sim`].

use crate::sim::Sim;

batwing_fmi::export_fmi2!(Sim);
