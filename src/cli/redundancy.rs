//! The redundancy commands (SPEC §13): `tandem` and `degraded`.

use anyhow::anyhow;

use super::args::{DegradedArgs, ReportFormat, TandemArgs};
use super::failure::{Failure, input, internal};
use super::shared_args::load_design;
use crate::analysis::redundancy::{self, Redundancy, RedundancyError, RedundancyOptions};
use crate::design::{Body2Section, Design, TandemSection};
use crate::export::redundancy::{DegradedReport, TandemReport};

/// The redundancy analysis of a design: bad values (the design's, body 2's, X_s) are bad
/// input (exit 2), a failed solve is not.
pub(super) fn analyse(design: &Design, options: &RedundancyOptions) -> Result<Redundancy, Failure> {
    redundancy::redundancy(design, options).map_err(|e| match e {
        RedundancyError::Invalid(v) => input(v),
        e @ RedundancyError::SeizedOutOfRange { .. } => input(e),
        other => internal(other),
    })
}

/// `valve-designer tandem`.
pub fn tandem(args: TandemArgs) -> Result<String, Failure> {
    let TandemArgs {
        design,
        body2,
        desync_um,
        format,
    } = args;
    let mut design = load_design(&design)?;
    let mut body2_text = match design.tandem.as_ref().and_then(|t| t.body2.as_ref()) {
        Some(b) => format!("body 1 with [tandem.body2] {}", b.overridden()),
        None => "same as body 1".to_string(),
    };
    if let Some(source) = body2.source() {
        let other = crate::io::design::load(&source)?;
        other.validate()?;
        let t = design.tandem.get_or_insert_with(TandemSection::default);
        t.body2 = Some(Body2Section::from_design(&other));
        body2_text = format!("edges, flow, restriction, supply of {}", other.name);
    }
    if let Some(d) = desync_um {
        design
            .tandem
            .get_or_insert_with(TandemSection::default)
            .desync_um = d;
    }
    design.validate()?;
    let r = analyse(&design, &RedundancyOptions::default())?;
    let report = TandemReport::new(&design, &body2_text, &r);
    if let Some(key) = report.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    Ok(match format {
        ReportFormat::Text => report.to_text(),
        ReportFormat::Json => format!("{}\n", report.to_json()),
    })
}

/// `valve-designer degraded`.
pub fn degraded(args: DegradedArgs) -> Result<String, Failure> {
    let DegradedArgs {
        design,
        seized_mm,
        format,
    } = args;
    let design = load_design(&design)?;
    design.validate()?;
    let options = RedundancyOptions {
        seized_at_m: seized_mm.map(crate::units::mm_to_m),
        ..RedundancyOptions::default()
    };
    let r = analyse(&design, &options)?;
    let report = DegradedReport::new(&design.name, &r);
    if let Some(key) = report.non_finite_key() {
        return Err(internal(anyhow!("internal error: {key} is not finite")));
    }
    Ok(match format {
        ReportFormat::Text => report.to_text(),
        ReportFormat::Json => format!("{}\n", report.to_json()),
    })
}
