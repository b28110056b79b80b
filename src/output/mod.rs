//! Writers of results: CSV and JSON tables ([`report`]), display units
//! ([`units`]), atomic file output ([`mod@write`]) and PNG diagrams ([`plot`]).

pub mod plot;
pub mod report;
pub mod units;
pub mod write;
