//! The stability matrix (SPEC §15) as text and JSON, in engineering units.

use std::fmt::Write as _;

use crate::analysis::dynamics::stability::{CaseRun, StabilityMatrix, Verdict};

/// What `stability` prints.
pub struct Matrix<'a> {
    /// The design's name.
    pub design_name: &'a str,
    /// The runs.
    pub matrix: &'a StabilityMatrix,
}

/// The verdict's figures in words: final position and settling time, or the limit
/// cycle's amplitude and frequency, or the spread left.
#[must_use]
pub fn verdict_detail(v: &Verdict) -> String {
    match *v {
        Verdict::Settles {
            final_m,
            settling_s,
        } => format!(
            "at {:.3} mm after {:.3} s",
            crate::units::m_to_mm(final_m),
            settling_s
        ),
        Verdict::LimitCycle {
            amplitude_m,
            freq_hz,
        } => format!(
            "±{:.1} µm at {:.2} Hz",
            crate::units::m_to_um(amplitude_m),
            freq_hz
        ),
        Verdict::Creeps { rate_m_s, .. } => {
            format!(
                "{:.1} µm/s at the end, no oscillation",
                crate::units::m_to_um(rate_m_s)
            )
        }
    }
}

fn run_json(r: &CaseRun) -> serde_json::Value {
    let c = &r.condition;
    let mut v = serde_json::json!({
        "case": r.name,
        "anchorage_factor": c.anchorage_factor,
        "anchorage_n_per_mm": 1e-3 * c.anchorage_n_m,
        "mass_factor": c.mass_factor,
        "mass_kg": c.mass_kg,
        "load_fraction": c.load_fraction,
        "load_n": c.load_n,
        "input_end_s": r.input_end_s,
        "verdict": r.verdict.key(),
    });
    match r.verdict {
        Verdict::Settles {
            final_m,
            settling_s,
        } => {
            v["final_mm"] = crate::units::m_to_mm(final_m).into();
            v["settling_s"] = settling_s.into();
        }
        Verdict::LimitCycle {
            amplitude_m,
            freq_hz,
        } => {
            v["amplitude_um"] = crate::units::m_to_um(amplitude_m).into();
            v["freq_hz"] = freq_hz.into();
        }
        Verdict::Creeps { spread_m, rate_m_s } => {
            v["spread_um"] = crate::units::m_to_um(spread_m).into();
            v["rate_um_s"] = crate::units::m_to_um(rate_m_s).into();
        }
    }
    v
}

impl Matrix<'_> {
    /// The JSON: the nominal anchorage, the reversibility load, the count of limit
    /// cycles and one object per run.
    #[must_use]
    pub fn to_json(&self) -> serde_json::Value {
        let m = self.matrix;
        serde_json::json!({
            "design": self.design_name,
            "nominal_anchorage_n_per_mm": 1e-3 * m.nominal_anchorage_n_m,
            "reversibility_load_n": m.reversibility_load_n,
            "runs_count": m.runs.len(),
            "limit_cycles": m.limit_cycles(),
            "runs": m.runs.iter().map(run_json).collect::<Vec<_>>(),
        })
    }

    /// The text: one row per run.
    #[must_use]
    pub fn to_text(&self) -> String {
        let m = self.matrix;
        let mut s = String::new();
        let _ = writeln!(s, "Stability matrix of {} (SPEC §15)", self.design_name);
        let _ = writeln!(
            s,
            "  nominal anchorage {:.0} N/mm, load base: the servo's reversibility load (both bodies) {:.0} N",
            1e-3 * m.nominal_anchorage_n_m,
            m.reversibility_load_n
        );
        let _ = writeln!(
            s,
            "  {:>3}  {:<26} {:>11} {:>8} {:>8}  verdict",
            "run", "case", "anchorage", "mass", "load"
        );
        for (k, r) in m.runs.iter().enumerate() {
            let c = &r.condition;
            let _ = writeln!(
                s,
                "  {:>3}  {:<26} {:>6.0} N/mm {:>5.1} kg {:>6.0} N  {} {}",
                k + 1,
                r.name,
                1e-3 * c.anchorage_n_m,
                c.mass_kg,
                c.load_n,
                r.verdict.label(),
                verdict_detail(&r.verdict)
            );
        }
        let _ = writeln!(
            s,
            "  {} runs, {} limit cycle(s)",
            m.runs.len(),
            m.limit_cycles()
        );
        s
    }

    /// Run `k`'s trace (1-based, as the text numbers them) as CSV: `t_s, lever_mm, rod_mm`.
    #[must_use]
    pub fn trace_csv(&self, k: usize) -> Option<String> {
        let r = self.matrix.runs.get(k.checked_sub(1)?)?;
        let mut s = String::from("t_s,lever_mm,rod_mm\n");
        for p in &r.trace {
            let _ = writeln!(
                s,
                "{},{},{}",
                p[0],
                crate::units::m_to_mm(p[1]),
                crate::units::m_to_mm(p[2])
            );
        }
        Some(s)
    }
}
