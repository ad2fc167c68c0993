//! A valve flow-gain test for SPEC E16: the ports joined through a flowmeter, the flow
//! and (when measured) the port and valve-supply pressures at each opening.

use super::measured::openings;
use super::table::{CsvError, read_table};
use crate::analysis::bench::flow_test::FlowTest;
use crate::units::{M3_S_PER_L_MIN, PA_PER_BAR};

/// Columns a flow-test CSV may have: `opening_mm` or `opening_pct`, `flow_l_min`
/// (signed, > 0 for X > 0), optional `pc_bar` (common port pressure) and `pv_bar` (valve
/// supply pressure after the restriction).
pub const FLOW_TEST_COLUMNS: [&str; 5] = [
    "opening_mm",
    "opening_pct",
    "flow_l_min",
    "pc_bar",
    "pv_bar",
];

/// Reads a valve flow-gain test. Spreadsheet habits accepted (`;`, decimal comma).
///
/// # Errors
/// [`CsvError`] with the line: no opening column, no `flow_l_min`, an unknown column,
/// text in a number cell, a short row, openings that do not increase.
pub fn read_flow_test(text: &str, name: &str) -> Result<FlowTest, CsvError> {
    let table = read_table(text, &FLOW_TEST_COLUMNS)?;
    let (opening, unit) = openings(&table)?;
    let column = |c: &str, scale: f64| -> Option<Vec<f64>> {
        let i = table.header.iter().position(|h| h == c)?;
        Some(table.rows.iter().map(|(_, v)| v[i] * scale).collect())
    };
    let flow_m3_s =
        column("flow_l_min", M3_S_PER_L_MIN).ok_or_else(|| CsvError::MissingColumn {
            line: table.header_line,
            column: "flow_l_min".to_string(),
            header: table.header.join(", "),
        })?;
    Ok(FlowTest {
        name: name.to_string(),
        line: table.rows.iter().map(|(l, _)| *l).collect(),
        opening,
        opening_unit: unit,
        flow_m3_s,
        port_pa: column("pc_bar", PA_PER_BAR),
        valve_supply_pa: column("pv_bar", PA_PER_BAR),
    })
}

#[cfg(test)]
mod tests {
    use super::read_flow_test;

    #[test]
    fn reads_openings_flows_and_optional_pressures() {
        let t = read_flow_test(
            "opening_pct;flow_l_min;pc_bar\n-50;-3,5;17\n50;3,5;17,5\n",
            "t",
        )
        .unwrap();
        assert_eq!(t.opening, vec![-50.0, 50.0]);
        assert_eq!(t.line, vec![2, 3]);
        assert!((t.flow_m3_s[1] * 60_000.0 - 3.5).abs() < 1e-12);
        assert!((t.port_pa.as_ref().unwrap()[1] - 17.5e5).abs() < 1e-6);
        assert!(t.valve_supply_pa.is_none());
    }

    #[test]
    fn names_a_missing_flow_column_and_a_wrong_one() {
        let e = read_flow_test("opening_mm,pc_bar\n0,1\n1,2\n", "t").unwrap_err();
        assert!(e.to_string().contains("missing column 'flow_l_min'"), "{e}");
        let e = read_flow_test("opening_mm,flow_lmin\n0,1\n1,2\n", "t").unwrap_err();
        assert!(e.to_string().contains("unknown column 'flow_lmin'"), "{e}");
        let e = read_flow_test("opening_mm,flow_l_min\n0,1\n1,x\n", "t").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }
}
