//! The C functions of FMI 3.0 that BatWing3.fmu exports: the framework's, for BatWing's
//! simulation (`batwing_fmu::Sim`, whose `Fmi3Model` impl adds the arrays).

use batwing_fmu::Sim;

batwing_fmi::export_fmi3!(Sim);
