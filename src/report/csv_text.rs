//! CSV text: rows of cells quoted as the csv crate writes them, numbers in full precision.

use crate::error::{Error, Result};

/// Renders rows as CSV with a header.
pub fn csv_string(header: &[String], rows: &[Vec<String>]) -> Result<String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let fail = |e: csv::Error| Error::Numerical {
        stage: "csv",
        detail: e.to_string(),
    };
    writer.write_record(header).map_err(fail)?;
    for row in rows {
        writer.write_record(row).map_err(fail)?;
    }
    let bytes = writer.into_inner().map_err(|e| Error::Numerical {
        stage: "csv",
        detail: e.to_string(),
    })?;
    Ok(String::from_utf8(bytes).expect("csv of UTF-8 strings is UTF-8"))
}

/// Formats a float for CSV: shortest round-trip representation; empty for `None` or
/// non-finite values (a value that does not exist).
pub fn csv_number(value: Option<f64>) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:e}"),
        _ => String::new(),
    }
}
