//! The paper's study (docs/model.md §7): scenarios, the parallel runner, the claims, and
//! the report with its tables, CSV series and figures.

pub mod claims;
pub mod figures;
pub mod output;
pub mod recording;
pub mod results;
pub mod runner;
pub mod scenario;

pub use runner::{Delayed, Study, run_case, run_study, run_study_with};
pub use scenario::Scenario;
