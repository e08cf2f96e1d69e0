//! The harness: jobs that run a scene many times and report on the runs.
//!
//! - [`sweep`] runs every variant and resolution that [`plan`] lays out and
//!   reports error against wall time ([`sweep_report`]), with the observed
//!   order of convergence and the Richardson extrapolation
//!   ([`convergence`]), each run repeated from slightly different starts
//!   where asked ([`replicas`]);
//! - [`stability`] runs stiff and extreme cases, each with the verdict its
//!   script expects;
//! - both go through the one case loop of [`cases`];
//! - [`overlay`] draws finished runs on one set of comparison plots, and
//!   redraws a folder's plots from its CSV files.

pub mod cases;
pub mod convergence;
pub mod overlay;
pub mod plan;
pub mod replicas;
pub mod shard;
pub mod stability;
pub mod sweep;
pub mod sweep_report;
