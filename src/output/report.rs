//! The summary builder ([`Summary`]: unit-suffixed keys, converted values)
//! that every result's summary is written with, and the LEGACY dynamic
//! result: [`Report`], a summary `Value` and a [`Table`] of [`Cell`]s.
//!
//! Legacy: only `accel` still builds a [`Report`]; every other command
//! returns a typed result written through [`super::table`]. Once `accel`
//! has a typed result too, [`Report`], [`Table`] and [`Cell`] go.

use super::table::{json_entry, CsvCells, JsonHead, Output, Val};
use crate::units::{Quantity, UnitSystem};
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
use serde_json::{json, Map, Value};
use std::io::{self, Write};

pub use super::table::Column;

/// A table cell: SI number, text, or not defined (empty in CSV, null in JSON).
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Num(f64),
    /// A count or index (a gear), written without decimals.
    Int(i64),
    Text(String),
    Empty,
}

impl From<f64> for Cell {
    fn from(x: f64) -> Cell {
        if x.is_finite() {
            Cell::Num(x)
        } else {
            Cell::Empty
        }
    }
}

impl From<Option<f64>> for Cell {
    fn from(x: Option<f64>) -> Cell {
        x.map_or(Cell::Empty, Cell::from)
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Cell {
        Cell::Text(s.to_string())
    }
}

/// Columns and rows of SI values.
#[derive(Debug, Clone, Default)]
pub struct Table {
    pub columns: Vec<Column>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    pub fn new(columns: Vec<Column>) -> Table {
        Table {
            columns,
            rows: Vec::new(),
        }
    }
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }
}

/// Builds the summary object with unit-suffixed keys and converted values.
#[derive(Debug, Clone)]
pub struct Summary {
    units: UnitSystem,
    map: Map<String, Value>,
}

/// A JSON number of the SI value `x` in display units; `null` if not finite
/// or not defined.
pub fn number(q: Quantity, x: Option<f64>, units: UnitSystem) -> Value {
    match x {
        Some(x) if x.is_finite() => json!(q.convert(x, units)),
        _ => Value::Null,
    }
}

impl Summary {
    pub fn new(units: UnitSystem) -> Summary {
        Summary {
            units,
            map: Map::new(),
        }
    }
    /// `base_<unit>`: the SI value converted (`null` when `None`).
    pub fn num(&mut self, base: &str, q: Quantity, x: Option<f64>) -> &mut Self {
        self.map
            .insert(q.name(base, self.units), number(q, x, self.units));
        self
    }
    /// A value inserted as it is (text, integer, list).
    pub fn value(&mut self, key: &str, v: Value) -> &mut Self {
        self.map.insert(key.to_string(), v);
        self
    }
    /// `base_<unit>` of a value already in display units.
    pub fn display(&mut self, base: &str, q: Quantity, x: f64) -> &mut Self {
        self.value(&q.name(base, self.units), x.into())
    }
    /// A gear by its index from 0, written as its number from 1 (`null`
    /// when `None`).
    pub fn gear(&mut self, key: &str, index: Option<usize>) -> &mut Self {
        self.value(key, index.map_or(Value::Null, |g| (g + 1).into()))
    }
    /// A plain number as it is (no unit), `null` when `None` or not finite.
    pub fn plain(&mut self, key: &str, x: Option<f64>) -> &mut Self {
        self.value(key, x.map_or(Value::Null, Value::from))
    }
    /// A text, `null` when `None`.
    pub fn text(&mut self, key: &str, t: Option<&str>) -> &mut Self {
        self.value(key, t.map_or(Value::Null, Value::from))
    }
    /// A list of objects, each written by `item` with the same unit rules.
    pub fn list<T>(
        &mut self,
        key: &str,
        items: impl IntoIterator<Item = T>,
        item: impl Fn(&T, &mut Summary),
    ) -> &mut Self {
        let list = items
            .into_iter()
            .map(|x| {
                let mut o = self.object();
                item(&x, &mut o);
                o.into_value()
            })
            .collect();
        self.value(key, Value::Array(list))
    }
    /// A nested object with the same unit rules.
    pub fn object(&self) -> Summary {
        Summary::new(self.units)
    }
    pub fn into_value(self) -> Value {
        Value::Object(self.map)
    }
}

/// A command's whole result.
#[derive(Debug, Clone)]
pub struct Report {
    pub vehicle: String,
    pub command: &'static str,
    pub units: UnitSystem,
    pub summary: Value,
    pub table: Table,
}

/// Formats `x` with `decimals` decimals; `-0.000` is written `0.000` so that
/// tiny negative noise does not change a golden file.
pub fn fixed(x: f64, decimals: usize) -> String {
    let mut s = String::new();
    super::table::push_fixed(&mut s, x, decimals);
    s
}

impl Cell {
    /// The cell as the typed exporters read one.
    fn val(&self) -> Val<'_> {
        match self {
            Cell::Num(x) => Val::Num(*x),
            Cell::Int(i) => Val::Int(*i),
            Cell::Text(s) => Val::Text(s),
            Cell::Empty => Val::Empty,
        }
    }
}

impl Report {
    /// CSV: header row of unit-suffixed names, then the rows.
    pub fn write_csv<W: Write>(&self, out: W) -> io::Result<()> {
        let mut w = CsvCells::new(out, &self.table.columns, self.units)?;
        for row in &self.table.rows {
            for (cell, col) in row.iter().zip(&self.table.columns) {
                w.cell(col, cell.val())?;
            }
            w.end_row()?;
        }
        w.flush()
    }

    /// The JSON document (vehicle, command, units, summary, rows),
    /// full-precision numbers.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self.document()).unwrap_or(Value::Null)
    }

    fn document(&self) -> JsonDocument<'_> {
        JsonDocument {
            report: self,
            names: self
                .table
                .columns
                .iter()
                .map(|c| c.name(self.units))
                .collect(),
        }
    }

    /// The JSON document, serialised straight from the table (no
    /// intermediate `Value` per row: a long accel run has thousands).
    pub fn write_json<W: Write>(&self, mut out: W) -> io::Result<()> {
        serde_json::to_writer_pretty(&mut out, &self.document())?;
        out.write_all(b"\n")?;
        out.flush()
    }
}

impl Output for Report {
    fn command(&self) -> &'static str {
        self.command
    }
    fn write_csv(&self, out: &mut dyn Write) -> io::Result<()> {
        Report::write_csv(self, out)
    }
    fn write_json(&self, out: &mut dyn Write) -> io::Result<()> {
        Report::write_json(self, out)
    }
}

/// The JSON document of a [`Report`].
struct JsonDocument<'a> {
    report: &'a Report,
    names: Vec<String>,
}

impl Serialize for JsonDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.report;
        let mut m = s.serialize_map(Some(5))?;
        JsonHead {
            vehicle: &r.vehicle,
            command: r.command,
            units: r.units,
            summary: &r.summary,
        }
        .entries(&mut m)?;
        m.serialize_entry("rows", &JsonRows(self))?;
        m.end()
    }
}

struct JsonRows<'a>(&'a JsonDocument<'a>);

impl Serialize for JsonRows<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let doc = self.0;
        let mut seq = s.serialize_seq(Some(doc.report.table.rows.len()))?;
        for row in &doc.report.table.rows {
            seq.serialize_element(&JsonRow { doc, row })?;
        }
        seq.end()
    }
}

struct JsonRow<'a> {
    doc: &'a JsonDocument<'a>,
    row: &'a [Cell],
}

impl Serialize for JsonRow<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.doc.report;
        let mut m = s.serialize_map(Some(self.row.len()))?;
        for ((cell, col), name) in self.row.iter().zip(&r.table.columns).zip(&self.doc.names) {
            json_entry(&mut m, name, col, cell.val(), r.units)?;
        }
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_decimals_and_negative_zero() {
        assert_eq!(fixed(1.23456, 2), "1.23");
        assert_eq!(fixed(-0.0004, 3), "0.000");
        assert_eq!(fixed(-0.0006, 3), "-0.001");
    }

    #[test]
    fn csv_converts_units_and_leaves_undefined_empty() {
        let mut t = Table::new(vec![
            Column::new("speed", Quantity::Speed),
            Column::new("gear1", Quantity::Force),
        ]);
        t.push(vec![Cell::Num(10.0), Cell::Empty]);
        let r = Report {
            vehicle: "x".into(),
            command: "traction",
            units: UnitSystem::Si,
            summary: json!({}),
            table: t,
        };
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "speed_kmh,gear1_N\n36.00,\n"
        );
        let j = r.to_json();
        assert_eq!(j["rows"][0]["gear1_N"], Value::Null);
        assert_eq!(j["rows"][0]["speed_kmh"], json!(36.0));
    }
}
