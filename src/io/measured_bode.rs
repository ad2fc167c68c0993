//! A measured frequency response (CSV `freq_hz, gain_db, phase_deg`, optional
//! `amplitude_mm`; SPEC §15).

use super::table::{CsvError, read_table};
use crate::analysis::dynamics::measured::MeasuredBode;

/// Columns a measured-Bode CSV may have.
pub const MEASURED_BODE_COLUMNS: [&str; 4] = ["freq_hz", "gain_db", "phase_deg", "amplitude_mm"];

/// Reads a measured frequency response. Spreadsheet habits accepted (`;`, decimal comma).
///
/// # Errors
/// [`CsvError`] with the line: a missing or unknown column, text in a number cell, a
/// short row, no rows, frequencies that are not positive and increasing.
pub fn read_measured_bode(text: &str, name: &str) -> Result<MeasuredBode, CsvError> {
    let table = read_table(text, &MEASURED_BODE_COLUMNS)?;
    let column = |c: &str| -> Option<Vec<f64>> {
        let i = table.header.iter().position(|h| h == c)?;
        Some(table.rows.iter().map(|(_, v)| v[i]).collect())
    };
    let required = |c: &str| {
        column(c).ok_or_else(|| CsvError::MissingColumn {
            line: table.header_line,
            column: c.to_string(),
            header: table.header.join(", "),
        })
    };
    let freq_hz = required("freq_hz")?;
    let gain_db = required("gain_db")?;
    let phase_deg = required("phase_deg")?;
    if freq_hz.is_empty() {
        return Err(CsvError::Malformed {
            line: table.header_line,
            message: "no data rows: at least one frequency is needed".into(),
        });
    }
    let mut previous = 0.0;
    for (k, &f) in freq_hz.iter().enumerate() {
        if f <= previous {
            return Err(CsvError::ColumnNotIncreasing {
                line: table.rows[k].0,
                column: "freq_hz",
                value: f,
                previous,
            });
        }
        previous = f;
    }
    Ok(MeasuredBode {
        name: name.to_string(),
        freq_hz,
        gain_db,
        phase_deg,
        amplitude_mm: column("amplitude_mm"),
    })
}

#[cfg(test)]
mod tests {
    use super::read_measured_bode;

    #[test]
    fn reads_the_points_and_names_a_bad_file() {
        let m = read_measured_bode("freq_hz;gain_db;phase_deg\n0,1;-0,2;-6\n1;-0,5;-17\n", "m")
            .unwrap();
        assert_eq!(m.freq_hz, vec![0.1, 1.0]);
        assert_eq!(m.phase_deg, vec![-6.0, -17.0]);
        assert!(m.amplitude_mm.is_none());
        let e = read_measured_bode("freq_hz,gain_db\n1,0\n2,0\n", "m").unwrap_err();
        assert!(e.to_string().contains("missing column 'phase_deg'"), "{e}");
        let e = read_measured_bode("freq_hz,gain_db,phase_deg\n1,0,0\n1,0,0\n", "m").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = read_measured_bode("freq_hz,gain_db,phase_deg\n", "m").unwrap_err();
        assert!(e.to_string().contains("at least one frequency"), "{e}");
    }
}
