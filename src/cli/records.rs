//! Rows of named columns printed as an aligned table, CSV or JSON (`--format`), and numbers as
//! a person reads them.

use super::args::ReportFormat;
use serde_json::Value;

/// One cell: how a table and CSV show it, and its JSON value.
#[derive(Debug, Clone)]
pub struct Cell {
    /// For the table and CSV.
    pub text: String,
    /// For JSON.
    pub json: Value,
}

impl Cell {
    /// A text cell.
    pub fn text(text: impl Into<String>) -> Self {
        let text = text.into();
        Cell {
            json: Value::String(text.clone()),
            text,
        }
    }

    /// A number shown with `digits` decimals (trailing zeros kept, never `-0`), exact in JSON.
    pub fn number(value: f64, digits: usize) -> Self {
        Cell {
            text: fixed(value, digits),
            json: json_number(value),
        }
    }

    /// A whole number.
    pub fn count(value: u64) -> Self {
        Cell {
            text: value.to_string(),
            json: Value::from(value),
        }
    }

    /// A value that may be missing (empty in text, null in JSON).
    pub fn maybe(value: Option<f64>, digits: usize) -> Self {
        value.map_or(
            Cell {
                text: String::new(),
                json: Value::Null,
            },
            |v| Cell::number(v, digits),
        )
    }
}

/// `value` with `digits` decimals, without the minus sign of a negative zero (`-0.0000` is what
/// rounding a tiny negative number gives, and no reader wants it).
pub fn fixed(value: f64, digits: usize) -> String {
    let text = format!("{value:.digits$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}

/// A decimal as a person reads it: at most `digits` decimals, trailing zeros dropped
/// (`0.611111111111111111` → `0.6111`, `2.50` → `2.5`, `-0.0` → `0`).
pub fn readable(value: f64, digits: usize) -> String {
    let text = fixed(value, digits);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

fn json_number(value: f64) -> Value {
    // JSON has no -0 worth keeping, nor NaN.
    let value = if value == 0.0 { 0.0 } else { value };
    serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number)
}

/// Rows under named columns.
#[derive(Debug, Clone, Default)]
pub struct Records {
    /// Column names (snake case: they are CSV headers and JSON keys).
    pub columns: Vec<String>,
    /// The rows, a cell per column.
    pub rows: Vec<Vec<Cell>>,
}

impl Records {
    /// Records with these columns and no rows.
    pub fn new<S: Into<String>>(columns: impl IntoIterator<Item = S>) -> Self {
        Records {
            columns: columns.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Add a row.
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// An aligned table: numbers right-aligned, text left-aligned.
    pub fn table(&self) -> String {
        let widths: Vec<usize> = (0..self.columns.len())
            .map(|i| {
                self.rows
                    .iter()
                    .map(|r| r[i].text.chars().count())
                    .chain([self.columns[i].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let numeric: Vec<bool> = (0..self.columns.len())
            .map(|i| {
                self.rows
                    .iter()
                    .all(|r| r[i].json.is_number() || r[i].json.is_null())
                    && !self.rows.is_empty()
            })
            .collect();
        let line = |cells: Vec<&str>| {
            let mut out = String::new();
            for (i, cell) in cells.iter().enumerate() {
                if i > 0 {
                    out += "  ";
                }
                let pad = widths[i].saturating_sub(cell.chars().count());
                if numeric[i] {
                    out += &" ".repeat(pad);
                    out += cell;
                } else {
                    out += cell;
                    if i + 1 < cells.len() {
                        out += &" ".repeat(pad);
                    }
                }
            }
            out.trim_end().to_owned() + "\n"
        };
        let mut out = line(self.columns.iter().map(String::as_str).collect());
        for row in &self.rows {
            out += &line(row.iter().map(|c| c.text.as_str()).collect());
        }
        out
    }

    /// RFC 4180 CSV with a header.
    pub fn csv(&self) -> String {
        let mut writer = csv::Writer::from_writer(Vec::new());
        let _ = writer.write_record(&self.columns);
        for row in &self.rows {
            let _ = writer.write_record(row.iter().map(|c| c.text.as_str()));
        }
        String::from_utf8(writer.into_inner().unwrap_or_default()).unwrap_or_default()
    }

    /// The rows as JSON objects keyed by column (keys in serde_json's sorted order).
    pub fn json_rows(&self) -> Value {
        Value::Array(
            self.rows
                .iter()
                .map(|row| {
                    Value::Object(
                        self.columns
                            .iter()
                            .cloned()
                            .zip(row.iter().map(|c| c.json.clone()))
                            .collect(),
                    )
                })
                .collect(),
        )
    }

    /// In the chosen format (JSON: an array of objects, ending in a newline).
    pub fn render(&self, format: ReportFormat) -> String {
        match format {
            ReportFormat::Table => self.table(),
            ReportFormat::Csv => self.csv(),
            ReportFormat::Json => json_text(&self.json_rows()),
        }
    }
}

/// JSON, pretty-printed, ending in a newline as a text file does.
pub fn json_text(value: &Value) -> String {
    let mut text = serde_json::to_string_pretty(value).unwrap_or_default();
    text.push('\n');
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_negative_zero_and_no_run_of_digits() {
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(-0.5, 1), "-0.5");
        assert_eq!(readable(11.0 / 18.0, 4), "0.6111");
        assert_eq!(readable(2.5, 4), "2.5");
        assert_eq!(readable(-0.0, 4), "0");
        assert_eq!(readable(3.0, 4), "3");
    }

    #[test]
    fn records_print_in_three_formats() {
        let mut records = Records::new(["name", "mass_kg"]);
        records.push(vec![Cell::text("a, b"), Cell::number(0.5, 3)]);
        assert_eq!(records.table(), "name  mass_kg\na, b    0.500\n");
        assert_eq!(records.csv(), "name,mass_kg\n\"a, b\",0.500\n");
        assert_eq!(
            records.render(ReportFormat::Json),
            "[\n  {\n    \"mass_kg\": 0.5,\n    \"name\": \"a, b\"\n  }\n]\n"
        );
    }
}
