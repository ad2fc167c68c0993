//! Inverse slot design (SPEC §14): the slot whose speed gain follows the existing
//! servo's at every opening of both directions, with σ re-solved for the seized
//! consumption target (closed formula of §10, as pre-design), both no-load speeds in the
//! spec band and the manufacturing limits held — the best rectangle, the best trapezoid
//! and the best m-segment profile side by side, so that the price of each simplification
//! shows.
//!
//! The limits are built into the parametrisation, so every candidate respects them: the
//! widths follow from the first width and one slope per segment (`|dw/ds| ≤ S`, then
//! clamped to `[w_min, w_max]`, which never steepens a segment); free vertices get
//! segment lengths `L_j = L_min + (h − m·L_min)·f_j/Σf` (each at least `L_min`, summing to
//! h). The search minimises a p-norm (p = 8) of `v − v_ref` over the openings plus a
//! penalty outside the speed band (Nelder–Mead with restarts); the true worst |Δv| is what
//! is reported.

use crate::analysis::progress::{Cancelled, Progress};
use crate::analysis::statics::curves::{curves_at, opening_grid};
use crate::analysis::statics::mixability::SpeedReference;
use crate::design::{Design, ranges};
use crate::model::Servo;

use super::Rejected;
use super::predesign::size_restriction;

/// Manufacturing limits of a slot (editable; SPEC §14 defaults).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Manufacturing {
    /// Smallest width anywhere (mm).
    pub min_width_mm: f64,
    /// Largest |dw/ds| of a segment.
    pub max_slope: f64,
    /// Shortest segment (mm).
    pub min_segment_mm: f64,
}

impl Default for Manufacturing {
    fn default() -> Self {
        Self {
            min_width_mm: 0.1,
            max_slope: 5.0,
            min_segment_mm: 0.05,
        }
    }
}

/// Most segments of the inverse design (SPEC §14).
pub const MAX_SEGMENTS: usize = 8;

/// What to design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseOptions {
    /// Segments m of the profile (1…8).
    pub segments: usize,
    /// Inner vertices free along s (else equally spaced).
    pub free_vertices: bool,
    /// Manufacturing limits.
    pub limits: Manufacturing,
    /// Seized-consumption target σ is sized for (m³/s).
    pub q_max_m3_s: f64,
    /// No-load speed band (m/s).
    pub band_m_s: (f64, f64),
    /// Openings compared over ±x_max.
    pub points: usize,
    /// Model evaluations per search (one search per restart).
    pub evaluations_per_search: usize,
    /// The step of buildable restriction diameters (mm; the manufacturing rules',
    /// SPEC §16): each answer is also given with σ rounded to it.
    pub restriction_step_mm: f64,
    /// Design the adapted pair (SPEC §17, E20): each candidate is chamber 1's slot, and
    /// chamber 2's is it with every width / α (`Design::adapt_chamber2_to_jack`); the
    /// smallest width then holds for chamber 2's, so chamber 1's is at least α times it.
    /// Off: chamber 1's slot is designed, chamber 2's (if the design has one) kept.
    pub adapted: bool,
}

impl InverseOptions {
    /// The SPEC defaults with the spec limits in force (consumption target, speed band).
    #[must_use]
    pub fn from_limits(limits: &crate::analysis::SpecLimits, segments: usize) -> Self {
        Self {
            segments,
            free_vertices: false,
            limits: Manufacturing::default(),
            q_max_m3_s: crate::units::l_min_to_m3_s(limits.seized_consumption_max_l_min),
            restriction_step_mm: limits.manufacturing.restriction_step_mm,
            band_m_s: (
                crate::units::mm_s_to_m_s(limits.no_load_speed_min_mm_s),
                crate::units::mm_s_to_m_s(limits.no_load_speed_max_mm_s),
            ),
            points: 61,
            evaluations_per_search: 400,
            adapted: false,
        }
    }
}

/// One designed slot and how well it mixes.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// The design with this slot and its σ.
    pub design: Design,
    /// The slot's vertices `[s, w]` (mm).
    pub profile_mm: Vec<[f64; 2]>,
    /// Restriction diameter σ (mm); `None`: none needed.
    pub sigma_mm: Option<f64>,
    /// Worst |v − v_ref| over the compared openings (mm/s).
    pub worst_dv_mm_s: f64,
    /// Where (% of x_max).
    pub at_opening_pct: f64,
    /// No-load speeds, extension and retraction (mm/s).
    pub speeds_mm_s: (f64, f64),
    /// Seized consumption by the closed formula (L/min).
    pub seized_l_min: f64,
    /// Both speeds in the band.
    pub in_band: bool,
    /// The same slot with σ rounded to the buildable step, and its figures (SPEC §16);
    /// `None` without a restriction, or when its solve failed.
    pub buildable: Option<Box<Candidate>>,
}

/// The three answers side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct InverseResult {
    /// The best rectangle (one width).
    pub rectangle: Candidate,
    /// The best trapezoid (two widths).
    pub trapezoid: Candidate,
    /// The best m-segment profile.
    pub profile: Candidate,
    /// Segments of the profile.
    pub segments: usize,
    /// Model evaluations in all.
    pub evaluations: usize,
    /// Candidates where the model's solve failed on a valid design (rejected like those
    /// that make no valve, but counted: a well-posed search has none).
    pub solve_failures: usize,
}

/// Why there is no inverse design.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InverseError {
    /// A cancel was asked for.
    #[error("cancelled")]
    Cancelled,
    /// Out-of-range options, named with their allowed range.
    #[error("{0}")]
    Options(String),
    /// The design cannot be evaluated.
    #[error("the model could not evaluate the design: {0}")]
    Evaluation(String),
    /// The best candidate of a family has no score (why: [`Rejected`]).
    #[error("the best {family} has no score: {why}")]
    Best {
        /// Which family's best (rectangle, trapezoid, profile).
        family: &'static str,
        /// Why it has no score.
        why: Rejected,
    },
}

impl From<Cancelled> for InverseError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

/// A slot shape family: how the search variables give the vertices.
#[derive(Clone, Copy, Debug)]
struct Family {
    segments: usize,
    free: bool,
    rectangle: bool,
}

impl Family {
    /// What the answer of this family is called.
    fn name(self) -> &'static str {
        if self.rectangle {
            "rectangle"
        } else if self.segments == 1 && !self.free {
            "trapezoid"
        } else {
            "profile"
        }
    }

    /// Variables: w0, one slope per segment, and (free) one fraction per segment.
    fn dimension(self) -> usize {
        if self.rectangle {
            1
        } else {
            1 + self.segments + if self.free { self.segments } else { 0 }
        }
    }

    /// The box of the variables.
    fn bounds(self, limits: &Manufacturing) -> (Vec<f64>, Vec<f64>) {
        let w_max = ranges::LARGE_BASE_MM.max;
        let mut lo = vec![limits.min_width_mm];
        let mut hi = vec![w_max];
        if !self.rectangle {
            for _ in 0..self.segments {
                lo.push(-limits.max_slope);
                hi.push(limits.max_slope);
            }
            if self.free {
                for _ in 0..self.segments {
                    lo.push(0.05);
                    hi.push(1.0);
                }
            }
        }
        (lo, hi)
    }

    /// The vertices `[s, w]` (mm) of variables `x` for a slot of length `h_mm`.
    fn vertices(self, x: &[f64], h_mm: f64, limits: &Manufacturing) -> Vec<[f64; 2]> {
        let w_max = ranges::LARGE_BASE_MM.max;
        if self.rectangle {
            return vec![[0.0, x[0]], [h_mm, x[0]]];
        }
        let m = self.segments;
        #[allow(clippy::cast_precision_loss)]
        let lengths: Vec<f64> = if self.free {
            let f = &x[(1 + m)..=(2 * m)];
            let sum: f64 = f.iter().sum();
            let spare = h_mm - m as f64 * limits.min_segment_mm;
            f.iter()
                .map(|fj| limits.min_segment_mm + spare * fj / sum)
                .collect()
        } else {
            vec![h_mm / m as f64; m]
        };
        let mut out = vec![[0.0, x[0].clamp(limits.min_width_mm, w_max)]];
        let mut s = 0.0;
        for j in 0..m {
            s += lengths[j];
            let w = (out[j][1] + x[1 + j] * lengths[j]).clamp(limits.min_width_mm, w_max);
            out.push([if j + 1 == m { h_mm } else { s }, w]);
        }
        out
    }

    /// The variables of an existing profile `p` resampled to this family (equal spacing).
    fn start(self, p: &[[f64; 2]], h_mm: f64, limits: &Manufacturing) -> Vec<f64> {
        let width = |s: f64| {
            for w in p.windows(2) {
                if s <= w[1][0] {
                    let t = (s - w[0][0]) / (w[1][0] - w[0][0]).max(1e-12);
                    return w[0][1] + t * (w[1][1] - w[0][1]);
                }
            }
            p.last().map_or(1.0, |v| v[1])
        };
        if self.rectangle {
            // The width with the same full-open area.
            let area: f64 = p
                .windows(2)
                .map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]))
                .sum();
            return vec![(area / h_mm).max(limits.min_width_mm)];
        }
        let m = self.segments;
        #[allow(clippy::cast_precision_loss)]
        let l = h_mm / m as f64;
        let mut x = vec![width(0.0).max(limits.min_width_mm)];
        #[allow(clippy::cast_precision_loss)]
        for j in 0..m {
            let slope = (width(l * (j + 1) as f64) - width(l * j as f64)) / l;
            x.push(slope.clamp(-limits.max_slope, limits.max_slope));
        }
        if self.free {
            x.extend(std::iter::repeat_n(0.5, m));
        }
        x
    }
}

/// One evaluated candidate: the speeds on the grid and the objective.
struct Scored {
    objective: f64,
    candidate: Candidate,
}

/// Everything one evaluation needs.
struct Problem<'a> {
    design: &'a Design,
    reference: &'a SpeedReference,
    options: &'a InverseOptions,
    grid_pct: &'a [f64],
    h_mm: f64,
    /// Candidates the model failed on so far.
    solve_failures: &'a std::cell::Cell<usize>,
}

impl Problem<'_> {
    fn evaluate(&self, vertices: Vec<[f64; 2]>) -> Result<Scored, Rejected> {
        let mut d = self.design.clone();
        d.slot.set_profile(vertices.clone());
        if self.options.adapted {
            d.adapt_chamber2_to_jack();
        }
        let (sigma, servo) = size_restriction(&mut d, self.options.q_max_m3_s)?;
        self.score(d, &servo, vertices, sigma)
    }

    /// `c` with σ rounded to the buildable step, scored as it is.
    fn buildable(&self, c: &Candidate) -> Option<Box<Candidate>> {
        let step = self.options.restriction_step_mm;
        if !c.design.restriction.enabled || step <= 0.0 {
            return None;
        }
        let rules = crate::analysis::spec::manufacturing::ManufacturingRules {
            restriction_step_mm: step,
            ..Default::default()
        };
        let mut d = c.design.clone();
        d.restriction.diameter_mm = rules.buildable_diameter_mm(d.restriction.diameter_mm);
        let servo = d.to_servo().ok()?;
        let sigma = Some(d.restriction.diameter_mm * 1e-3);
        self.score(d, &servo, c.profile_mm.clone(), sigma)
            .ok()
            .map(|s| Box::new(s.candidate))
    }

    /// The figures of design `d` (its servo `servo`, slot `vertices`, σ in m).
    fn score(
        &self,
        d: Design,
        servo: &crate::model::Servo,
        vertices: Vec<[f64; 2]>,
        sigma: Option<f64>,
    ) -> Result<Scored, Rejected> {
        let x_max = servo.valve.x_max_m;
        let grid: Vec<f64> = self.grid_pct.iter().map(|p| p / 100.0 * x_max).collect();
        let v = curves_at(servo, grid)
            .map_err(|e| {
                self.solve_failures.set(self.solve_failures.get() + 1);
                Rejected::solve(e)
            })?
            .speed_m_s;
        let n = v.len();
        let (mut worst, mut at, mut sum) = (0.0f64, 0.0, 0.0);
        for (k, pct) in self.grid_pct.iter().enumerate() {
            if let Some(r) = self.reference.speed_at(*pct) {
                let dv = (v[k] - r).abs() * 1e3;
                sum += dv.powi(8);
                if dv > worst {
                    worst = dv;
                    at = *pct;
                }
            }
        }
        let (ext, ret) = (v[n - 1], -v[0]);
        let (lo, hi) = self.options.band_m_s;
        let outside = |s: f64| ((lo - s).max(0.0) + (s - hi).max(0.0)) * 1e3;
        let penalty = outside(ext) + outside(ret);
        let objective = sum.powf(1.0 / 8.0) + 50.0 * penalty;
        let seized = seized_l_min(servo);
        Ok(Scored {
            objective,
            candidate: Candidate {
                design: d,
                profile_mm: vertices,
                sigma_mm: sigma.map(|s| s * 1e3),
                worst_dv_mm_s: worst,
                at_opening_pct: at,
                speeds_mm_s: (ext * 1e3, ret * 1e3),
                seized_l_min: seized,
                in_band: penalty == 0.0,
                buildable: None,
            },
        })
    }

    /// Nelder–Mead with restarts from the best point, within `budget` evaluations.
    fn search(
        &self,
        family: Family,
        start: Vec<f64>,
        progress: &Progress,
        evaluations: &mut usize,
    ) -> Result<Candidate, InverseError> {
        let (lo, hi) = family.bounds(&self.options.limits);
        let budget = self.options.evaluations_per_search;
        let mut best_x = start;
        let mut best = f64::INFINITY;
        for (restart, step) in [0.3, 0.1, 0.03].into_iter().enumerate() {
            let per = if restart == 0 { budget / 2 } else { budget / 4 };
            let (x, f, _) = crate::numerics::nelder_mead(
                |x| {
                    if progress.cancelled() {
                        return f64::INFINITY;
                    }
                    *evaluations += 1;
                    progress.set_done(*evaluations);
                    let v = family.vertices(x, self.h_mm, &self.options.limits);
                    // A candidate that makes no valve, or that the model failed on
                    // (counted in `solve_failures`), is a rejected point.
                    self.evaluate(v).map_or(1e9, |s| s.objective)
                },
                &best_x,
                step,
                &lo,
                &hi,
                per.max(family.dimension() + 2),
                1e-10,
            );
            progress.check()?;
            if f < best {
                best = f;
                best_x = x;
            }
        }
        let v = family.vertices(&best_x, self.h_mm, &self.options.limits);
        self.report(family, v)
    }

    /// The candidate as reported: on the analysis' own grid (401 openings), so that the
    /// worst |Δv| is the one `report` gives for the design.
    fn report(&self, family: Family, vertices: Vec<[f64; 2]>) -> Result<Candidate, InverseError> {
        let grid = opening_grid(100.0, crate::analysis::AnalysisOptions::default().points);
        let fine = Problem {
            grid_pct: &grid,
            ..*self
        };
        fine.evaluate(vertices)
            .map(|s| s.candidate)
            .map_err(|why| InverseError::Best {
                family: family.name(),
                why,
            })
    }
}

/// Seized-spool consumption by the closed formula (L/min), SPEC §10.
fn seized_l_min(servo: &Servo) -> f64 {
    crate::units::m3_s_to_l_min(servo.seized_consumption_closed_m3_s())
}

/// The inverse design of `design`'s slot against `reference` (its slot length, slot
/// count, edges, jack and the rest kept). `progress` counts model evaluations; a cancel
/// stops within one.
///
/// # Errors
/// [`InverseError::Options`] for segments outside 1…8, limits that leave no slot (e.g.
/// `m·L_min > h`), [`InverseError::Cancelled`], [`InverseError::Evaluation`].
pub fn inverse_slot(
    design: &Design,
    reference: &SpeedReference,
    options: &InverseOptions,
    progress: &Progress,
) -> Result<InverseResult, InverseError> {
    check_options(design, options)?;
    let m = options.segments;
    let h_mm = design.slot.length_mm;
    let options = &searched_options(design, options)?;
    let l = &options.limits;
    let grid = opening_grid(100.0, options.points.max(11));
    let solve_failures = std::cell::Cell::new(0);
    let problem = Problem {
        design,
        reference,
        options,
        grid_pct: &grid,
        h_mm,
        solve_failures: &solve_failures,
    };
    progress.set_total(3 * options.evaluations_per_search);
    let current = design.slot.as_profile();
    let mut evaluations = 0;
    let rectangle_family = Family {
        segments: 1,
        free: false,
        rectangle: true,
    };
    let trapezoid_family = Family {
        segments: 1,
        free: false,
        rectangle: false,
    };
    let profile_family = Family {
        segments: m,
        free: options.free_vertices,
        rectangle: false,
    };
    let rectangle = problem.search(
        rectangle_family,
        rectangle_family.start(&current, h_mm, l),
        progress,
        &mut evaluations,
    )?;
    let trapezoid = problem.search(
        trapezoid_family,
        trapezoid_family.start(&current, h_mm, l),
        progress,
        &mut evaluations,
    )?;
    // The profile starts from the better of the current slot and the best trapezoid.
    let from_trapezoid = profile_family.start(&trapezoid.profile_mm, h_mm, l);
    let from_current = profile_family.start(&current, h_mm, l);
    let score = |x: &[f64]| {
        problem
            .evaluate(profile_family.vertices(x, h_mm, l))
            .map_or(f64::INFINITY, |s| s.objective)
    };
    let start = if score(&from_trapezoid) <= score(&from_current) {
        from_trapezoid
    } else {
        from_current
    };
    evaluations += 2;
    let profile = problem.search(profile_family, start, progress, &mut evaluations)?;
    progress.set_total(evaluations);
    progress.set_done(evaluations);
    let with_buildable = |mut c: Candidate| {
        c.buildable = problem.buildable(&c);
        c
    };
    Ok(InverseResult {
        rectangle: with_buildable(rectangle),
        trapezoid: with_buildable(trapezoid),
        profile: with_buildable(profile),
        segments: m,
        evaluations,
        solve_failures: solve_failures.get(),
    })
}

/// The options' segments and limits against the design's slot, and the design itself.
fn check_options(design: &Design, options: &InverseOptions) -> Result<(), InverseError> {
    let m = options.segments;
    if !(1..=MAX_SEGMENTS).contains(&m) {
        return Err(InverseError::Options(format!(
            "segments = {m}: must be in 1…{MAX_SEGMENTS}"
        )));
    }
    let l = &options.limits;
    if !(l.min_width_mm > 0.0 && l.min_width_mm < ranges::LARGE_BASE_MM.max) {
        return Err(InverseError::Options(format!(
            "min width = {} mm: must be in 0…{} mm (exclusive)",
            l.min_width_mm,
            ranges::LARGE_BASE_MM.max
        )));
    }
    if !(l.max_slope > 0.0 && l.max_slope.is_finite()) {
        return Err(InverseError::Options(format!(
            "max slope = {}: must be above 0",
            l.max_slope
        )));
    }
    let h_mm = design.slot.length_mm;
    #[allow(clippy::cast_precision_loss)]
    if !(l.min_segment_mm >= 0.0 && l.min_segment_mm * m as f64 <= h_mm) {
        return Err(InverseError::Options(format!(
            "min segment = {} mm: {m} segments of at least that do not fit in the slot length h = {h_mm} mm",
            l.min_segment_mm
        )));
    }
    design
        .validate()
        .map_err(|e| InverseError::Evaluation(e.to_string()))?;
    Ok(())
}

/// The options the search runs with: for the adapted pair, chamber 2's (its smallest
/// width scaled so that chamber 1's, its widths times α, holds the limit).
fn searched_options(
    design: &Design,
    options: &InverseOptions,
) -> Result<InverseOptions, InverseError> {
    let l = &options.limits;
    // The adapted pair: chamber 2's widths (chamber 1's / α) hold the smallest width.
    let pair;
    let options = if options.adapted {
        pair = InverseOptions {
            limits: Manufacturing {
                min_width_mm: l.min_width_mm * design.jack.s1_mm2 / design.jack.s2_mm2,
                ..*l
            },
            ..*options
        };
        &pair
    } else {
        options
    };
    let l = &options.limits;
    if l.min_width_mm >= ranges::LARGE_BASE_MM.max {
        return Err(InverseError::Options(format!(
            "min width = {:.3} mm for chamber 2's slot: chamber 1's would be at least {:.3} mm, not below {} mm",
            l.min_width_mm * design.jack.s2_mm2 / design.jack.s1_mm2,
            l.min_width_mm,
            ranges::LARGE_BASE_MM.max
        )));
    }
    Ok(*options)
}

/// The largest |dw/ds| of a profile and its shortest segment (mm).
#[must_use]
pub fn slope_and_shortest(p: &[[f64; 2]]) -> (f64, f64) {
    p.windows(2).fold((0.0f64, f64::INFINITY), |(k, l), w| {
        let len = w[1][0] - w[0][0];
        (k.max(((w[1][1] - w[0][1]) / len).abs()), l.min(len))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_candidate_that_makes_no_valve_is_rejected_as_invalid_not_as_a_failed_solve() {
        let design = crate::design::presets::default_design();
        let stand_in = crate::design::presets::load("trapezoid-a0.6").expect("preset");
        let reference = SpeedReference::from_design(
            &stand_in,
            crate::analysis::ReferenceKind::ModelStandIn,
            201,
        )
        .expect("computes");
        let options = InverseOptions::from_limits(&crate::analysis::SpecLimits::default(), 2);
        let grid = opening_grid(100.0, 21);
        let failures = std::cell::Cell::new(0);
        let problem = Problem {
            design: &design,
            reference: &reference,
            options: &options,
            grid_pct: &grid,
            h_mm: design.slot.length_mm,
            solve_failures: &failures,
        };
        let h = design.slot.length_mm;
        // Wider than any slot may be: no valid design.
        let wide = problem.evaluate(vec![[0.0, 50.0], [h, 50.0]]);
        assert!(
            matches!(wide, Err(Rejected::Invalid(_))),
            "{:?}",
            wide.err()
        );
        let fine = problem.evaluate(vec![[0.0, 0.8], [h, 1.2]]);
        assert!(fine.is_ok(), "{:?}", fine.err());
        assert_eq!(failures.get(), 0, "neither was a failed solve");
        let best = problem.report(
            Family {
                segments: 1,
                free: false,
                rectangle: true,
            },
            vec![[0.0, 50.0], [h, 50.0]],
        );
        let e = best.expect_err("no valid design").to_string();
        assert!(
            e.starts_with("the best rectangle has no score: it makes no valid design:"),
            "{e}"
        );
    }
}
