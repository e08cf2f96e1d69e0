//! What a run writes: the series, the summary, plots and snapshots.

pub mod plot;
pub mod report;
pub mod run_summary;
pub mod series;
pub mod snapshot;
pub mod summary;
pub mod surface;
pub mod vtk;
