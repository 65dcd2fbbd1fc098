//! The FMI 2.0 adapter: the C types, the call sequence, an instance and its saved states,
//! the generic bodies of the 44 C functions and [`crate::export_fmi2!`] that exports them
//! for a model, the modelDescription.xml and documentation writers.
//!
//! Bottom-up: `ffi`, `mode`, `calls`, `logger`, `snapshot`, `instance`, `guard`, then the
//! functions by group (`common`, `values`, `fmu_states`, `model_exchange`,
//! `co_simulation`), `structure` (the ModelStructure), `xml`, `doc` and `export`.

pub mod calls;
pub mod co_simulation;
pub mod common;
pub mod doc;
pub mod export;
pub mod ffi;
pub mod fmu_states;
pub mod guard;
pub mod instance;
pub mod logger;
pub mod mode;
pub mod model_exchange;
pub mod snapshot;
pub mod structure;
pub mod values;
pub mod xml;

pub use export::EXPORTED;
pub use instance::Instance;
pub use logger::Logger;
pub use mode::Mode;
pub use snapshot::Snapshot;
