//! Rows of data as CSV: the one writer for every table the lab writes (reports, the data
//! beside the charts).
//!
//! A row is any `Serialize` struct, flattened fields included; its field names are the
//! header. Numbers are written as Rust prints them (`0.000041`, not `4.1e-5`), a missing
//! value (`None`) as an empty field, and the `csv` crate quotes what needs quoting.

use std::io::{self, Write};

use serde::Serialize;
use serde_json::Value;

/// Writes `rows` as CSV: the field names of the first row as the header, then one record
/// per row. No rows write nothing.
///
/// # Errors
/// If writing fails, or a row is not a flat record (a field that is a list or a nested
/// struct that is not flattened).
pub fn write_csv<T: Serialize>(rows: &[T], out: impl Write) -> io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    for (i, row) in rows.iter().enumerate() {
        let Value::Object(fields) = serde_json::to_value(row).map_err(io::Error::other)? else {
            return Err(io::Error::other("a CSV row must be a struct"));
        };
        if i == 0 {
            writer.write_record(fields.keys())?;
        }
        let record: Vec<String> = fields.values().map(field_text).collect::<io::Result<_>>()?;
        writer.write_record(&record)?;
    }
    writer.flush()
}

/// One value as a CSV field.
fn field_text(value: &Value) -> io::Result<String> {
    Ok(match value {
        Value::Null => String::new(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => u.to_string(),
            (None, Some(i), _) => i.to_string(),
            (None, None, Some(f)) => f.to_string(),
            (None, None, None) => n.to_string(),
        },
        Value::String(s) => s.clone(),
        Value::Array(_) | Value::Object(_) => {
            return Err(io::Error::other("a CSV field must be a single value"));
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        b: f64,
        c: Option<u32>,
    }

    #[derive(Serialize)]
    struct Row {
        name: String,
        a: u64,
        #[serde(flatten)]
        inner: Inner,
        d: i32,
    }

    #[test]
    fn flattened_fields_keep_their_place_and_numbers_print_as_rust_prints_them() {
        let rows = [
            Row {
                name: "plain".into(),
                a: 1,
                inner: Inner {
                    b: 4.1e-5,
                    c: Some(7),
                },
                d: -3,
            },
            Row {
                name: "with, a comma and \"quotes\"".into(),
                a: 2,
                inner: Inner { b: 1.0, c: None },
                d: 0,
            },
        ];
        let mut out = Vec::new();
        write_csv(&rows, &mut out).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "name,a,b,c,d\nplain,1,0.000041,7,-3\n\"with, a comma and \"\"quotes\"\"\",2,1,,0\n"
        );
    }

    #[test]
    fn no_rows_write_nothing() {
        let mut out = Vec::new();
        write_csv::<Row>(&[], &mut out).unwrap();
        assert!(out.is_empty());
    }
}
