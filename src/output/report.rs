//! A command's result as one value: summary and table, SI inside, written as
//! CSV (fixed decimals per column) or JSON (full precision).

use crate::units::{Quantity, UnitSystem};
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
use serde_json::{json, Map, Value};
use std::io::{self, Write};

/// One column: its base name (`speed`, `gear1`), its quantity (which gives
/// the unit suffix and the conversion) and its CSV decimals.
#[derive(Debug, Clone)]
pub struct Column {
    pub base: String,
    pub quantity: Quantity,
    pub decimals: usize,
    /// The cells are already in display units (AASHTO's own km/h–m or
    /// mph–ft arithmetic); only the name follows the quantity.
    pub in_display_units: bool,
}

impl Column {
    pub fn new(base: impl Into<String>, quantity: Quantity) -> Column {
        Column {
            base: base.into(),
            quantity,
            decimals: quantity.decimals(),
            in_display_units: false,
        }
    }
    /// A column whose cells are already in display units, with `decimals`.
    pub fn display(base: impl Into<String>, quantity: Quantity, decimals: usize) -> Column {
        Column {
            base: base.into(),
            quantity,
            decimals,
            in_display_units: true,
        }
    }
    /// The SI value `x` in this column's display unit.
    pub fn convert(&self, x: f64, units: UnitSystem) -> f64 {
        if self.in_display_units {
            x
        } else {
            self.quantity.convert(x, units)
        }
    }
    /// A column of plain numbers written with `decimals` decimals.
    pub fn plain(base: impl Into<String>, decimals: usize) -> Column {
        Column {
            base: base.into(),
            quantity: Quantity::Plain,
            decimals,
            in_display_units: false,
        }
    }
    pub fn name(&self, units: UnitSystem) -> String {
        self.quantity.name(&self.base, units)
    }
}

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
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The I/O error inside a CSV error, so a broken pipe stays recognisable.
fn csv_io(e: csv::Error) -> io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => io::Error::other(format!("{other:?}")),
    }
}

impl Report {
    /// CSV: header row of unit-suffixed names, then the rows.
    pub fn write_csv<W: Write>(&self, out: W) -> io::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let u = self.units;
        w.write_record(self.table.columns.iter().map(|c| c.name(u)))
            .map_err(csv_io)?;
        let mut record: Vec<String> = Vec::with_capacity(self.table.columns.len());
        for row in &self.table.rows {
            record.clear();
            for (cell, col) in row.iter().zip(&self.table.columns) {
                record.push(match cell {
                    // Never "NaN" or "inf" in a table: not defined is empty.
                    Cell::Num(x) if !x.is_finite() => String::new(),
                    Cell::Num(x) => fixed(col.convert(*x, u), col.decimals),
                    Cell::Int(i) => i.to_string(),
                    Cell::Text(s) => s.clone(),
                    Cell::Empty => String::new(),
                });
            }
            w.write_record(&record).map_err(csv_io)?;
        }
        w.flush()
    }

    /// The JSON document of SPEC §3, full-precision numbers.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(JsonDocument {
            report: self,
            names: self.column_names(),
        })
        .unwrap_or(Value::Null)
    }

    /// Column names with their unit suffixes, in table order.
    fn column_names(&self) -> Vec<String> {
        self.table
            .columns
            .iter()
            .map(|c| c.name(self.units))
            .collect()
    }

    /// The JSON document, serialised straight from the table (no
    /// intermediate `Value` per row: a long accel run has thousands).
    pub fn write_json<W: Write>(&self, mut out: W) -> io::Result<()> {
        let doc = JsonDocument {
            report: self,
            names: self.column_names(),
        };
        serde_json::to_writer_pretty(&mut out, &doc)?;
        out.write_all(b"\n")?;
        out.flush()
    }
}

/// SPEC §3's JSON: vehicle, command, units, summary, rows.
struct JsonDocument<'a> {
    report: &'a Report,
    names: Vec<String>,
}

impl Serialize for JsonDocument<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.report;
        let mut m = s.serialize_map(Some(5))?;
        m.serialize_entry("vehicle", &r.vehicle)?;
        m.serialize_entry("command", r.command)?;
        m.serialize_entry("units", r.units.name())?;
        m.serialize_entry("summary", &r.summary)?;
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
            match cell {
                // A value that cannot be written as a JSON number is null.
                Cell::Num(x) => m.serialize_entry(
                    name,
                    &Some(col.convert(*x, r.units)).filter(|v| v.is_finite()),
                )?,
                Cell::Int(i) => m.serialize_entry(name, i)?,
                Cell::Text(t) => m.serialize_entry(name, t)?,
                Cell::Empty => m.serialize_entry(name, &None::<f64>)?,
            }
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
