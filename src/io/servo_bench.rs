//! Servo-bench data (SPEC §17): rod speeds at held inputs, and a time response.

use super::table::{CsvError, Table, read_table};
use crate::analysis::bench::servo_data::{Bodies, MeasuredResponse, ServoAxis, ServoSpeeds};

/// Columns a servo-speed CSV may have: the input, `opening_pct` or `lever_mm` (one of
/// them); `speed_mm_s` (positive extension); optional `load_n` (positive opposes
/// extension) and `body` (0 both bodies, 1 body 1 alone, 2 body 2 alone).
pub const SERVO_SPEED_COLUMNS: [&str; 5] =
    ["opening_pct", "lever_mm", "speed_mm_s", "load_n", "body"];

/// Columns of a time-response CSV: `t_s` (strictly increasing), `lever_mm`, `rod_mm`.
pub const RESPONSE_COLUMNS: [&str; 3] = ["t_s", "lever_mm", "rod_mm"];

fn required(table: &Table, name: &str) -> Result<usize, CsvError> {
    table.column(name)
}

fn values(table: &Table, i: usize, scale: f64) -> Vec<f64> {
    table.rows.iter().map(|(_, v)| v[i] * scale).collect()
}

/// Reads servo-bench speeds. Rows may come in any order (a load sweep, each body).
/// Spreadsheet habits accepted (`;`, decimal comma).
///
/// # Errors
/// [`CsvError`] with the line: no input column or both, no `speed_mm_s`, an unknown
/// column, text in a number cell, a short row, a `body` other than 0, 1, 2, fewer than
/// two rows.
pub fn read_servo_speeds(text: &str, name: &str) -> Result<ServoSpeeds, CsvError> {
    let table = read_table(text, &SERVO_SPEED_COLUMNS)?;
    let has = |c: &str| table.header.iter().any(|h| h == c);
    let axis = match (has("opening_pct"), has("lever_mm")) {
        (true, false) => ServoAxis::OpeningPct,
        (false, true) => ServoAxis::LeverMm,
        (true, true) => {
            return Err(CsvError::Malformed {
                line: table.header_line,
                message: "both opening_pct and lever_mm: give one input column".into(),
            });
        }
        (false, false) => {
            return Err(CsvError::MissingColumn {
                line: table.header_line,
                column: "opening_pct or lever_mm".into(),
                header: table.header.join(", "),
            });
        }
    };
    let speed = required(&table, "speed_mm_s")?;
    if table.rows.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: table.rows.len(),
        });
    }
    let bodies = match table.column("body") {
        Ok(i) => Some(
            table
                .rows
                .iter()
                .map(|(line, v)| {
                    Bodies::from_code(v[i]).ok_or_else(|| CsvError::Malformed {
                        line: *line,
                        message: format!("body = {}: must be 0 (both bodies), 1 (body 1 alone) or 2 (body 2 alone)", v[i]),
                    })
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
        Err(_) => None,
    };
    let input = required(&table, axis.column())?;
    if axis == ServoAxis::OpeningPct
        && let Some((line, v)) = table.rows.iter().find(|(_, v)| v[input].abs() > 100.0)
    {
        return Err(CsvError::Malformed {
            line: *line,
            message: format!(
                "opening_pct = {}: must be in −100…100 (% of x_max; the spool stops there)",
                v[input]
            ),
        });
    }
    Ok(ServoSpeeds {
        name: name.to_string(),
        line: table.rows.iter().map(|(l, _)| *l).collect(),
        axis,
        input: values(&table, input, 1.0),
        speed_m_s: values(&table, speed, 1e-3),
        load_n: table.column("load_n").ok().map(|i| values(&table, i, 1.0)),
        bodies,
    })
}

/// Reads a servo-bench time response: the lever signal and the rod's position.
///
/// # Errors
/// [`CsvError`] with the line: a missing or unknown column, text in a number cell, times
/// that do not increase, fewer than two rows.
pub fn read_response(text: &str, name: &str) -> Result<MeasuredResponse, CsvError> {
    let table = read_table(text, &RESPONSE_COLUMNS)?;
    let (t, lever, rod) = (
        required(&table, "t_s")?,
        required(&table, "lever_mm")?,
        required(&table, "rod_mm")?,
    );
    if table.rows.len() < 2 {
        return Err(CsvError::TooFewRows {
            rows: table.rows.len(),
        });
    }
    for w in table.rows.windows(2) {
        if w[1].1[t] <= w[0].1[t] {
            return Err(CsvError::ColumnNotIncreasing {
                line: w[1].0,
                column: "t_s",
                value: w[1].1[t],
                previous: w[0].1[t],
            });
        }
    }
    Ok(MeasuredResponse {
        name: name.to_string(),
        line: table.rows.iter().map(|(l, _)| *l).collect(),
        t_s: values(&table, t, 1.0),
        lever_m: values(&table, lever, 1e-3),
        rod_m: values(&table, rod, 1e-3),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_speeds_with_loads_and_bodies() {
        let s = read_servo_speeds(
            "lever_mm;speed_mm_s;load_n;body\n-2;-50,5;0;1\n2;51;-100;2\n",
            "s",
        )
        .unwrap();
        assert_eq!(s.axis, ServoAxis::LeverMm);
        assert_eq!(s.input, vec![-2.0, 2.0]);
        assert!((s.speed_m_s[0] + 0.0505).abs() < 1e-12);
        assert_eq!(s.load_n, Some(vec![0.0, -100.0]));
        assert_eq!(s.bodies, Some(vec![Bodies::Body1, Bodies::Body2]));
    }

    #[test]
    fn names_what_is_wrong() {
        let e =
            read_servo_speeds("opening_pct,lever_mm,speed_mm_s\n1,1,1\n2,2,2\n", "s").unwrap_err();
        assert!(
            e.to_string().contains("both opening_pct and lever_mm"),
            "{e}"
        );
        let e = read_servo_speeds("speed_mm_s\n1\n2\n", "s").unwrap_err();
        assert!(
            e.to_string()
                .contains("missing column 'opening_pct or lever_mm'"),
            "{e}"
        );
        let e = read_servo_speeds("opening_pct,speed_mm_s,body\n1,1,0\n2,2,3\n", "s").unwrap_err();
        assert!(e.to_string().contains("line 3: body = 3"), "{e}");
        let e = read_servo_speeds("opening_pct,speed_mm_s\n1,1\n120,2\n", "s").unwrap_err();
        assert!(
            e.to_string()
                .contains("line 3: opening_pct = 120: must be in −100…100"),
            "{e}"
        );
        let e = read_servo_speeds("opening_pct,speed\n1,1\n2,2\n", "s").unwrap_err();
        assert!(e.to_string().contains("unknown column 'speed'"), "{e}");
        let e = read_response("t_s,lever_mm,rod_mm\n0,0,0\n0,1,0\n", "r").unwrap_err();
        assert!(
            e.to_string().contains("line 3: t_s = 0 does not increase"),
            "{e}"
        );
    }
}
