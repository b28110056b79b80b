//! Writers of results: CSV and JSON tables ([`report`]), atomic file output
//! ([`write`]) and PNG diagrams ([`plot`]). Display units are in
//! [`crate::units`].

pub mod plot;
pub mod report;
pub mod write;
