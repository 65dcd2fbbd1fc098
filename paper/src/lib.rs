#![doc = include_str!("../README.md")]

pub mod atlas_plot;
pub mod cot_map;
pub mod error;
pub mod figures;
pub mod findings;
pub mod model_vs_paper;
pub mod plots;
pub mod records;
pub mod report;
pub mod run;
pub mod setup_map;
pub mod setup_report;
pub mod setups;
pub mod study;

pub use error::PaperError;
pub use report::StudySetup;
pub use run::{write_study, StudySummary};
pub use study::{CaseStatus, Study};
