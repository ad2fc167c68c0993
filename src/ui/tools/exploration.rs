//! The exploration tools' jobs and results, held by the store: what Run starts (an
//! [`ExploreRequest`] built from the tab's forms), the workers, the last result of each
//! tool with the views built on its worker, and the last error.

use std::sync::Arc;

use crate::analysis::SpecLimits;
use crate::analysis::SpeedReference;
use crate::analysis::dynamics::closed_loop::ClosedLoopOptions;
use crate::analysis::dynamics::templates::Template;
use crate::analysis::explore::allocate::{self, AllocateError, AllocateOptions, Allocation};
use crate::analysis::explore::doe::{self, Desirability, Factor, Plan, Response};
use crate::analysis::explore::inverse::{InverseError, InverseOptions};
use crate::analysis::explore::montecarlo::{self, McOptions, McResult, Tolerance};
use crate::analysis::explore::predesign::{self, PreDesign, Targets, TrapezoidOptimum};
use crate::analysis::explore::tolerances::ToleranceSet;
use crate::design::Design;
use crate::export::markdown::{doe_markdown, mc_markdown, predesign_markdown};
use crate::ui::worker::{Job, Wake};

use super::explore::{OPTIMIZER_EVALUATIONS, Tool};
use super::inverse::{InverseOutput, start_inverse};
use super::montecarlo::{McView, run_growing};
use crate::analysis::explore::doe::DoeStudy as DoeOutput;

/// A tool to run with its settings (from the tab's forms).
#[derive(Clone, Debug, PartialEq)]
pub enum ExploreRequest {
    /// Pre-design: a rectangle stepped from the design's width, or a trapezoid of small
    /// base `a_mm` stepped in S_max; σ sized for `q_max_l_min`.
    PreDesign {
        /// Trapezoid (else rectangle).
        trapezoid: bool,
        /// Small base of the trapezoid (mm).
        a_mm: f64,
        /// Seized consumption target (L/min).
        q_max_l_min: f64,
    },
    /// A virtual DOE.
    Doe {
        /// Factors and levels.
        factors: Vec<Factor>,
        /// The plan.
        plan: Plan,
        /// The responses used and their goals.
        used: Vec<(Response, Desirability)>,
    },
    /// The tolerance Monte Carlo.
    MonteCarlo {
        /// Samples.
        samples: usize,
        /// Seed.
        seed: u64,
        /// Tolerances.
        tolerances: Vec<Tolerance>,
    },
    /// The trapezoid optimiser.
    Optimizer {
        /// Keep the Bode diagram inside the template in force.
        with_bode: bool,
    },
    /// The inverse slot design.
    Inverse(InverseOptions),
}

impl ExploreRequest {
    /// The tool it runs.
    #[must_use]
    pub fn tool(&self) -> Tool {
        match self {
            Self::PreDesign { .. } => Tool::PreDesign,
            Self::Doe { .. } => Tool::Doe,
            Self::MonteCarlo { .. } => Tool::MonteCarlo,
            Self::Optimizer { .. } => Tool::Optimizer,
            Self::Inverse(_) => Tool::Inverse,
        }
    }
}

/// What *Allocate tolerances* starts (SPEC §16): the Monte Carlo's samples and seed, the
/// tolerances it starts from, the target.
#[derive(Clone, Debug, PartialEq)]
pub struct AllocateRequest {
    /// Samples per yield estimate.
    pub samples: usize,
    /// Seed of the common random numbers (the re-check uses seed + 1).
    pub seed: u64,
    /// The tolerances it starts from.
    pub set: ToleranceSet,
    /// The target yield (%).
    pub target_yield_pct: f64,
    /// The proposal of the draws (plain or importance sampling).
    pub importance: allocate::Importance,
}

/// The sheets an allocation evaluates, about, per sample (the progress bar's total).
const ALLOCATION_SHEETS_PER_SAMPLE: usize = 8;

/// The Monte Carlo of `samples` and `seed` over `tolerances`, every item of the sheet as
/// the window shows it (the limits and template in force, the Bode tab's transferometer
/// run quasi-statically, the Redundancy tab's seized X_s).
fn mc_options(
    samples: usize,
    seed: u64,
    tolerances: Vec<Tolerance>,
    context: &RunContext<'_>,
) -> McOptions {
    McOptions {
        samples,
        seed,
        tolerances,
        limits: context.limits.clone(),
        closed_loop: Some(montecarlo::McClosedLoop {
            options: context.closed_loop.clone(),
            template: context.template.clone(),
        }),
        redundancy: true,
        seized_at_m: context.seized_at_m,
        ..McOptions::default()
    }
}

/// What a run is checked against besides the design: the sheet as the window shows it.
pub struct RunContext<'a> {
    /// The mixability reference in force.
    pub reference: &'a Arc<SpeedReference>,
    /// The Bode template in force (the optimiser's constraint, the Monte Carlo's items).
    pub template: &'a Template,
    /// The Bode tab's transferometer (the Monte Carlo runs it quasi-statically).
    pub closed_loop: &'a ClosedLoopOptions,
    /// The Redundancy tab's seized position (m).
    pub seized_at_m: Option<f64>,
    /// The spec limits in force.
    pub limits: &'a SpecLimits,
}

/// The exploration tools' jobs and last results.
#[derive(Default)]
pub struct Exploration {
    predesign_job: Option<Job<PreDesign, predesign::PreDesignError>>,
    doe_job: Option<Job<DoeOutput, doe::DoeError>>,
    mc_job: Option<Job<(McResult, McView), montecarlo::McError>>,
    /// Where the running Monte Carlo's worker puts its result so far.
    mc_growing_slot: Option<Arc<std::sync::Mutex<Option<Arc<McView>>>>>,
    /// The running Monte Carlo's result so far (taken from its slot once a frame): what
    /// the tab draws while it runs.
    pub mc_growing: Option<Arc<McView>>,
    opt_job: Option<Job<TrapezoidOptimum, predesign::OptimizeError>>,
    inverse_job: Option<Job<InverseOutput, InverseError>>,
    alloc_job: Option<Job<Allocation, AllocateError>>,
    /// The last allocation (SPEC §16).
    pub allocation: Option<Allocation>,
    /// Pre-design result.
    pub predesign: Option<PreDesign>,
    /// DOE result (virtual or from imported tests).
    pub doe: Option<DoeOutput>,
    /// Monte Carlo result.
    pub mc: Option<McResult>,
    /// What the Monte Carlo view draws, built once with the result on its worker.
    pub mc_view: Option<McView>,
    /// Optimiser result.
    pub optimum: Option<TrapezoidOptimum>,
    /// Inverse slot design result, with its curves built on the worker.
    pub inverse: Option<InverseOutput>,
    /// Last error or cancellation.
    pub message: Option<String>,
    /// The design each running tool's job started from.
    started_for: Vec<(Tool, Design)>,
    /// The design each tool's last result was computed for (its job's start).
    computed_for: Vec<(Tool, Design)>,
}

impl Exploration {
    /// True while any tool runs.
    #[must_use]
    pub fn running(&self) -> bool {
        self.predesign_job.is_some()
            || self.doe_job.is_some()
            || self.mc_job.is_some()
            || self.opt_job.is_some()
            || self.inverse_job.is_some()
            || self.alloc_job.is_some()
    }

    /// The first tool whose job runs (not the allocation).
    #[must_use]
    pub fn running_tool(&self) -> Option<Tool> {
        Tool::ALL.into_iter().find(|&t| self.progress(t).is_some())
    }

    /// The allocation's progress (sheets evaluated, estimated total) while it runs.
    #[must_use]
    pub fn allocation_progress(&self) -> Option<(usize, usize)> {
        self.alloc_job.as_ref().map(Job::progress)
    }

    /// Cancels the allocation: it stops at its next sheet; the previous one stays.
    pub fn cancel_allocation(&mut self) {
        if let Some(j) = &self.alloc_job {
            j.cancel();
            self.message = Some("cancelling…".into());
        }
    }

    /// Starts an allocation on `design` against `context` on a worker.
    pub fn start_allocation(
        &mut self,
        request: AllocateRequest,
        design: &Design,
        context: &RunContext<'_>,
        wake: Wake,
    ) {
        let d = design.clone();
        let r = context.reference.clone();
        let options = AllocateOptions {
            target_yield_pct: request.target_yield_pct,
            mc: mc_options(request.samples, request.seed, Vec::new(), context),
            check_seed: request.seed.wrapping_add(1),
            set: request.set,
            curve_targets_pct: allocate::CURVE_TARGETS_PCT.to_vec(),
            importance: request.importance,
        };
        let total = request.samples * ALLOCATION_SHEETS_PER_SAMPLE
            + allocate::expected_recheck_sheets(&options);
        let started = Job::spawn("allocate", total, wake, move |p| {
            allocate::allocate(&d, &r, &options, &p.cancel, &p.done)
        });
        match started {
            Ok(j) => {
                self.alloc_job = Some(j);
                self.message = None;
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// The design `tool`'s last result was computed for (its job's start).
    #[must_use]
    pub fn computed_for(&self, tool: Tool) -> Option<&Design> {
        self.computed_for
            .iter()
            .find(|(t, _)| *t == tool)
            .map(|(_, d)| d)
    }

    fn started(&mut self, tool: Tool, design: &Design) {
        self.started_for.retain(|(t, _)| *t != tool);
        self.started_for.push((tool, design.clone()));
    }

    fn arrived(&mut self, tool: Tool) {
        if let Some(k) = self.started_for.iter().position(|(t, _)| *t == tool) {
            let (_, d) = self.started_for.remove(k);
            self.computed_for.retain(|(t, _)| *t != tool);
            self.computed_for.push((tool, d));
        }
    }

    /// The running Monte Carlo's result so far: the newest view its worker built (none
    /// once no Monte Carlo runs).
    fn take_growing(&mut self) {
        if let Some(slot) = &self.mc_growing_slot
            && let Ok(mut latest) = slot.lock()
            && let Some(view) = latest.take()
        {
            self.mc_growing = Some(view);
        }
        if self.mc_job.is_none() {
            self.mc_growing_slot = None;
            self.mc_growing = None;
        }
    }

    /// Collects finished jobs; returns a one-line summary of each for the session log.
    pub fn update(&mut self) -> Vec<(&'static str, String)> {
        self.take_growing();
        let mut done = Vec::new();
        macro_rules! collect {
            ($job:ident, $name:literal, $store:expr) => {
                collect!($job, $name, None, $store)
            };
            ($job:ident, $name:literal, $tool:expr, $store:expr) => {
                if let Some(r) = self.$job.as_ref().and_then(Job::poll) {
                    self.$job = None;
                    match r {
                        Ok(v) => {
                            if let Some(tool) = $tool {
                                self.arrived(tool);
                            }
                            let summary = ($store)(self, v);
                            done.push(($name, summary));
                            self.message = None;
                        }
                        Err(e) => self.message = Some(e.to_string()),
                    }
                }
            };
        }
        collect!(alloc_job, "allocate", |s: &mut Self, a: Allocation| {
            let summary = crate::export::markdown::allocation_markdown(&a);
            s.allocation = Some(a);
            summary
        });
        collect!(
            predesign_job,
            "predesign",
            Some(Tool::PreDesign),
            |s: &mut Self, p: PreDesign| {
                let summary = predesign_markdown(&p);
                s.predesign = Some(p);
                summary
            }
        );
        collect!(
            doe_job,
            "doe",
            Some(Tool::Doe),
            |s: &mut Self, d: DoeOutput| {
                let summary = doe_markdown(&d);
                s.doe = Some(d);
                summary
            }
        );
        collect!(
            mc_job,
            "montecarlo",
            Some(Tool::MonteCarlo),
            |s: &mut Self, (m, view): (McResult, McView)| {
                let summary = mc_markdown(&m);
                s.mc = Some(m);
                s.mc_view = Some(view);
                s.mc_growing = None;
                s.mc_growing_slot = None;
                summary
            }
        );
        collect!(
            opt_job,
            "trapezoid_optimizer",
            Some(Tool::Optimizer),
            |s: &mut Self, o: TrapezoidOptimum| {
                let summary = format!(
                    "optimum a = {:.4} mm, S_max = {:.4} mm², worst |Δv| {:.2} mm/s, feasible {}{}",
                    o.a_mm,
                    o.s_max_mm2,
                    o.worst_dv_mm_s,
                    o.feasible,
                    crate::analysis::explore::solve_failures_note(o.solve_failures)
                );
                s.optimum = Some(o);
                summary
            }
        );
        collect!(
            inverse_job,
            "inverse_slot",
            Some(Tool::Inverse),
            |s: &mut Self, o: InverseOutput| {
                let r = &o.result;
                let summary = format!(
                    "inverse slot: rectangle {:.2}, trapezoid {:.2}, {}-segment profile {:.2} mm/s worst |Δv| ({} evaluations{})",
                    r.rectangle.worst_dv_mm_s,
                    r.trapezoid.worst_dv_mm_s,
                    r.segments,
                    r.profile.worst_dv_mm_s,
                    r.evaluations,
                    crate::analysis::explore::solve_failures_note(r.solve_failures)
                );
                s.inverse = Some(o);
                summary
            }
        );
        done
    }

    /// Starts `request` on `design` against `context` on a worker (the tool's previous
    /// result stays until the new one arrives); a failure to start is the message.
    pub fn start(
        &mut self,
        request: ExploreRequest,
        design: &Design,
        context: &RunContext<'_>,
        wake: Wake,
    ) {
        let d = design.clone();
        let r = context.reference.clone();
        self.started(request.tool(), design);
        let started = match request {
            ExploreRequest::PreDesign {
                trapezoid,
                a_mm,
                q_max_l_min,
            } => {
                let targets = Targets {
                    q_max_m3_s: crate::units::l_min_to_m3_s(q_max_l_min),
                    restriction_step_mm: context.limits.manufacturing.restriction_step_mm,
                    ..Targets::default()
                };
                Job::spawn("predesign", 2, wake, move |p| {
                    if trapezoid {
                        predesign::trapezoid(&d, &targets, a_mm, 2000, p)
                    } else {
                        predesign::rectangular(&d, &targets, d.slot.small_base_mm, 300, p)
                    }
                })
                .map(|j| self.predesign_job = Some(j))
            }
            ExploreRequest::Doe {
                factors,
                plan,
                used,
            } => {
                let total = doe::run_count(&factors, plan).unwrap_or(0);
                let limits = context.limits.clone();
                Job::spawn("doe", total, wake, move |p| {
                    let responses: Vec<Response> = used.iter().map(|(r, _)| *r).collect();
                    let goals: Vec<Desirability> = used.iter().map(|(_, g)| *g).collect();
                    doe::virtual_study(
                        &d, factors, plan, &responses, goals, &r, &limits, &p.cancel, &p.done,
                    )
                })
                .map(|j| self.doe_job = Some(j))
            }
            ExploreRequest::MonteCarlo {
                samples,
                seed,
                tolerances,
            } => {
                // Every item of the sheet, against the user's limits and template.
                let options = mc_options(samples, seed, tolerances, context);
                let growing = Arc::new(std::sync::Mutex::new(None));
                self.mc_growing = None;
                self.mc_growing_slot = Some(growing.clone());
                let w = wake.clone();
                Job::spawn("montecarlo", samples, wake, move |p| {
                    run_growing(&d, &r, &options, p, &|view| {
                        if let Ok(mut slot) = growing.lock() {
                            *slot = Some(Arc::new(view));
                        }
                        w();
                    })
                })
                .map(|j| self.mc_job = Some(j))
            }
            ExploreRequest::Optimizer { with_bode } => {
                let template = with_bode.then(|| context.template.clone());
                // The spec limits' speed band (the user's).
                let l = context.limits;
                let band = (
                    crate::units::mm_s_to_m_s(l.no_load_speed_min_mm_s),
                    crate::units::mm_s_to_m_s(l.no_load_speed_max_mm_s),
                );
                Job::spawn("optimiser", OPTIMIZER_EVALUATIONS, wake, move |p| {
                    predesign::optimize_trapezoid(
                        &d,
                        &r,
                        band,
                        template.as_ref(),
                        OPTIMIZER_EVALUATIONS,
                        p,
                    )
                })
                .map(|j| self.opt_job = Some(j))
            }
            ExploreRequest::Inverse(options) => {
                start_inverse(&d, r, options, context.limits.mixability_max_mm_s, wake)
                    .map(|j| self.inverse_job = Some(j))
            }
        };
        self.message = started.err().map(|e| e.to_string());
    }

    /// A DOE study of real test results (imported for `design`): it replaces the DOE
    /// result.
    pub fn set_doe(&mut self, study: DoeOutput, design: &Design) {
        self.computed_for.retain(|(t, _)| *t != Tool::Doe);
        self.computed_for.push((Tool::Doe, design.clone()));
        self.doe = Some(study);
        self.message = None;
    }

    /// Cancels `tool`'s job: it stops at its next step, then the tab says "cancelled"
    /// and keeps the previous result.
    pub fn cancel(&mut self, tool: Tool) {
        match tool {
            Tool::PreDesign => self.predesign_job.as_ref().map(Job::cancel),
            Tool::Doe => self.doe_job.as_ref().map(Job::cancel),
            Tool::MonteCarlo => self.mc_job.as_ref().map(Job::cancel),
            Tool::Optimizer => self.opt_job.as_ref().map(Job::cancel),
            Tool::Inverse => self.inverse_job.as_ref().map(Job::cancel),
        };
        self.message = Some("cancelling…".into());
    }

    /// `tool`'s job progress: (done, total, what a step is), while it runs.
    #[must_use]
    pub fn progress(&self, tool: Tool) -> Option<(usize, usize, &'static str)> {
        match tool {
            Tool::PreDesign => self.predesign_job.as_ref().map(|j| (j.progress(), "steps")),
            Tool::Doe => self.doe_job.as_ref().map(|j| (j.progress(), "runs")),
            Tool::MonteCarlo => self.mc_job.as_ref().map(|j| (j.progress(), "samples")),
            Tool::Optimizer => self.opt_job.as_ref().map(|j| (j.progress(), "evaluations")),
            Tool::Inverse => self
                .inverse_job
                .as_ref()
                .map(|j| (j.progress(), "model evaluations")),
        }
        .map(|((done, total), what)| (done, total, what))
    }

    /// True when `tool` has a result to export (without building its CSV).
    #[must_use]
    pub fn has_result(&self, tool: Tool) -> bool {
        match tool {
            Tool::PreDesign => self.predesign.is_some(),
            Tool::Doe => self.doe.is_some(),
            Tool::MonteCarlo => self.mc.is_some(),
            Tool::Optimizer => self.optimum.is_some(),
            Tool::Inverse => self.inverse.is_some(),
        }
    }

    /// CSV of `tool`'s last result.
    #[must_use]
    pub fn csv(&self, tool: Tool) -> Option<String> {
        use crate::export::csv;
        match tool {
            Tool::PreDesign => self.predesign.as_ref().map(csv::predesign_to_csv),
            Tool::Doe => self
                .doe
                .as_ref()
                .map(|d| csv::doe_to_csv(&d.factors, &d.response_keys, &d.runs, &d.y)),
            Tool::MonteCarlo => self.mc.as_ref().map(csv::montecarlo_to_csv),
            Tool::Optimizer => self.optimum.as_ref().map(|o| {
                format!(
                    "a_mm,s_max_mm2,worst_dv_mm_s,speed_ext_mm_s,speed_ret_mm_s,feasible\n{},{},{},{},{},{}\n",
                    o.a_mm, o.s_max_mm2, o.worst_dv_mm_s, o.speeds_mm_s.0, o.speeds_mm_s.1, o.feasible
                )
            }),
            Tool::Inverse => self
                .inverse
                .as_ref()
                .map(|o| crate::export::inverse::to_csv(&o.result)),
        }
    }
}

/// What the tab asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum ExploreAction {
    /// Start a tool with these settings.
    Run(Box<ExploreRequest>),
    /// Cancel the tool's job.
    Cancel(Tool),
    /// Make this tool's result the design (one undoable edit; asked first when the
    /// design changed since the tool's job started).
    Apply(Tool, Box<Design>),
    /// Export the last result of the tool as CSV.
    ExportCsv(Tool),
    /// Import real test results for the DOE (CSV).
    ImportDoeResults,
    /// Allocate the tolerances (SPEC §16) on a worker.
    Allocate(Box<AllocateRequest>),
    /// Cancel the allocation.
    CancelAllocation,
    /// Make these the Monte Carlo's tolerances (one edit, undone by *Undo apply*).
    ApplyTolerances(Box<ToleranceSet>),
    /// Restore the tolerances from before the last *Apply*.
    UndoTolerances,
    /// Save the tolerances as a tolerance file (TOML).
    SaveTolerances,
    /// Open a tolerance file (TOML).
    OpenTolerances,
}

impl super::WindowTool for Exploration {
    fn name(&self) -> &'static str {
        if self.alloc_job.is_some() {
            "tolerance allocation"
        } else {
            self.running_tool().map_or("exploration", Tool::name)
        }
    }
    /// Collects finished jobs; each result is logged by the session recording.
    fn poll(&mut self, _: &super::Tick<'_>) -> Vec<super::ToolEvent> {
        self.update()
            .into_iter()
            .map(|(tool, summary)| super::ToolEvent::Record { tool, summary })
            .collect()
    }
    fn busy(&self) -> bool {
        self.running()
    }
    fn progress(&self) -> Option<(usize, usize)> {
        self.running_tool()
            .and_then(|t| self.progress(t))
            .map(|(done, total, _)| (done, total))
            .or_else(|| self.allocation_progress())
    }
    fn cancel(&mut self) {
        for tool in Tool::ALL {
            if self.progress(tool).is_some() {
                Exploration::cancel(self, tool);
            }
        }
        self.cancel_allocation();
    }
}
