//! Writers of results: CSV and JSON of typed results ([`table`]), the
//! summary builder and the legacy dynamic report ([`report`]), display units
//! ([`units`]), atomic file output ([`mod@write`]) and PNG diagrams ([`plot`]).

pub mod plot;
pub mod report;
pub mod table;
pub mod units;
pub mod write;
