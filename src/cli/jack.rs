//! `jack-size`: the chamber areas that hold required forces (SPEC §17, E19).

use clap::Args;

use super::failure::{Failure, input};
use super::formats::ReportFormat;
use crate::model::jack::size_jack;
use crate::units::{bar_to_pa, dan_to_n, m2_to_mm2, n_to_dan};

/// Arguments of `jack-size`.
#[derive(Args, Clone, Copy)]
pub struct JackSizeArgs {
    /// Force the servo must give in extension at full pressure (daN, all bodies).
    #[arg(long, value_name = "DAN")]
    pub ext_dan: f64,
    /// Force the servo must give in retraction at full pressure (daN, all bodies).
    #[arg(long, value_name = "DAN")]
    pub ret_dan: f64,
    /// Supply pressure P (bar, gauge).
    #[arg(long, value_name = "BAR", default_value_t = 35.0)]
    pub supply_bar: f64,
    /// Return pressure R (bar, gauge).
    #[arg(long, value_name = "BAR", default_value_t = 0.0)]
    pub return_bar: f64,
    /// Bodies sharing the forces equally (1…4).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub bodies: u32,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: ReportFormat,
}

/// Sizes one body's areas and prints them.
///
/// # Errors
/// Bodies outside 1…4, a supply not above the return, forces that give no area (exit
/// code 2), each named with its value.
pub fn jack_size_command(a: JackSizeArgs) -> Result<String, Failure> {
    if !(1..=4).contains(&a.bodies) {
        return Err(input(anyhow::anyhow!(
            "--bodies = {}: must be in 1…4",
            a.bodies
        )));
    }
    let n = f64::from(a.bodies);
    let (ext_n, ret_n) = (dan_to_n(a.ext_dan) / n, dan_to_n(a.ret_dan) / n);
    let s = size_jack(
        ext_n,
        ret_n,
        bar_to_pa(a.supply_bar),
        bar_to_pa(a.return_bar),
    )
    .map_err(input)?;
    let (s1, s2) = (m2_to_mm2(s.s1_m2), m2_to_mm2(s.s2_m2));
    Ok(match a.format {
        ReportFormat::Json => format!(
            "{:#}\n",
            serde_json::json!({
                "s1_mm2": s1,
                "s2_mm2": s2,
                "alpha": s.alpha(),
                "bodies": a.bodies,
                "per_body": {"ext_dan": n_to_dan(ext_n), "ret_dan": n_to_dan(ret_n)},
                "supply_bar": a.supply_bar,
                "return_bar": a.return_bar,
            })
        ),
        ReportFormat::Text => format!(
            "Jack sizing (E19), per body ({} bodies share the forces): {:.1} daN extension, {:.1} daN retraction at {} bar supply, {} bar return\n  S1 = {s1:.3} mm², S2 = {s2:.3} mm², α = S1/S2 = {:.4}\n",
            a.bodies,
            n_to_dan(ext_n),
            n_to_dan(ret_n),
            a.supply_bar,
            a.return_bar,
            s.alpha()
        ),
    })
}
