//! The recompute pipeline of the window: the workflow's stage 1 split so that a slider
//! drag sees its curves first. Two long-lived [`Latest`] workers take the newest request
//! only:
//!
//! ```text
//! request (revision) ─► statics: curves, load/speed, figures, mixability ─► published
//!                       └► slider marks of invalid ranges                 ─► published
//!                       └► test bench: model at the measured openings     ─► published
//!                       └► flow test: speed gain from the valve test      ─► published
//! statics arrived ────► redundancy: tandem, fight, lost, seized (SPEC §13)─► published
//!                       └► reachable domain's asymptotes (SPEC §15, E17)  ─► (with it)
//! ```
//!
//! Every message carries the [`Revision`] it was computed for; the app keeps a result
//! only while [`Revision`] says it is current (or shows it greyed as the last valid one).
//! Nothing here runs on the UI thread.

use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::analysis::bench::asymptotic::{AsymptoticFit, fit_asymptotes};
use crate::analysis::bench::flow_test::{FlowTest, SpeedFromFlow, SpeedFromFlowError};
use crate::analysis::bench::measured::{CurveError, MeasuredData, model_at_measured, model_errors};
use crate::analysis::redundancy::{Redundancy, RedundancyError, RedundancyOptions};
use crate::analysis::{
    Analysis, AnalysisError, EvaluateError, EvaluateOptions, SpecLimits, SpeedReference,
};
use crate::design::Design;
use crate::model::Servo;
use crate::ui::worker::{Latest, Stage, Wake};

/// Which inputs a result was computed for: the design's edit count and the count of
/// changes of everything else a stage reads (reference, limits, seized position, loaded
/// tests). A result is current when its revision equals the app's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Revision {
    /// Changes of the design.
    pub design: u64,
    /// Changes of the other inputs.
    pub inputs: u64,
}

pub use crate::ui::marks::Marks;

/// What stage 1 is asked for.
#[derive(Clone)]
pub struct Request {
    /// The inputs' revision.
    pub revision: Revision,
    /// The design (valid or not: the slider marks are computed for any design).
    pub design: Design,
    /// The design passed validation.
    pub valid: bool,
    /// The mixability reference.
    pub reference: Arc<SpeedReference>,
    /// The spec limits in force.
    pub limits: SpecLimits,
    /// The test bench's measured curves, when loaded.
    pub measured: Option<Arc<MeasuredData>>,
    /// The flow-gain test, when loaded.
    pub flow_test: Option<Arc<FlowTest>>,
    /// How long the design must stay unchanged before the slider marks are computed
    /// (zero: at once).
    pub quiet: Duration,
}

/// What the redundancy stage is asked for.
#[derive(Clone)]
pub struct RedundancyRequest {
    /// The inputs' revision.
    pub revision: Revision,
    /// The (valid) design.
    pub design: Design,
    /// Points and the seized position.
    pub options: RedundancyOptions,
    /// How long the design must stay unchanged before the analysis starts (zero: at
    /// once, as when the Redundancy tab is shown).
    pub quiet: Duration,
}

/// The statics stage's result.
#[derive(Clone, Debug)]
pub struct StaticsOutput {
    /// The design computed.
    pub design: Design,
    /// Its model (for the drawings).
    pub servo: Servo,
    /// Its static analysis (no redundancy items yet).
    pub analysis: Analysis,
    /// The reference ± the mixability band at the curves' openings.
    pub band: crate::ui::plots::ReferenceBand,
}

/// The test bench's model at the measured openings.
#[derive(Clone, Debug)]
pub struct BenchOutput {
    /// The model's curves at the measured openings.
    pub model: crate::analysis::CurveSet,
    /// The model's error against each measured curve.
    pub errors: Vec<CurveError>,
    /// The asymptotic pressure-gain fit of the measured pressures, when they were
    /// measured and the fit succeeded.
    pub asymptotic: Option<AsymptoticFit>,
}

/// A finished stage.
#[derive(Debug)]
pub enum Published {
    /// Curves, load/speed, figures, mixability.
    Statics {
        /// Inputs it was computed for.
        revision: Revision,
        /// The result or the analysis' own error.
        result: Result<Box<StaticsOutput>, EvaluateError>,
        /// Wall time of the stage.
        elapsed: Duration,
    },
    /// The slider marks.
    Marks {
        /// Inputs it was computed for.
        revision: Revision,
        /// The marks.
        marks: Arc<Marks>,
        /// Wall time of the stage.
        elapsed: Duration,
    },
    /// The test bench's model errors.
    Bench {
        /// Inputs it was computed for.
        revision: Revision,
        /// The result or the analysis' own error.
        result: Result<Box<BenchOutput>, AnalysisError>,
    },
    /// The flow test's prediction.
    FlowTest {
        /// Inputs it was computed for.
        revision: Revision,
        /// The result or the analysis' own error.
        result: Result<Box<SpeedFromFlow>, SpeedFromFlowError>,
    },
    /// A stage panicked (a bug): the worker goes on with the next request; the window
    /// says so and counts the revision's stages as done.
    Panicked {
        /// Inputs it was computed for.
        revision: Revision,
        /// The worker ("recompute", "redundancy").
        stage: &'static str,
        /// The panic's message.
        message: String,
    },
    /// Every stage of the statics worker for this revision is done (or was skipped: a
    /// newer request came).
    Finished {
        /// Inputs it was computed for.
        revision: Revision,
    },
    /// The redundancy analysis.
    Redundancy {
        /// Inputs it was computed for.
        revision: Revision,
        /// The result or the analysis' own error.
        result: Result<Box<Redundancy>, RedundancyError>,
        /// The reachable domain's asymptotes (SPEC §15, E17; the tandem's too), as the
        /// Reachable domain tab draws them.
        reachable: Result<Box<crate::ui::reachable_view::ReachableView>, RedundancyError>,
        /// Wall time of the stage.
        elapsed: Duration,
    },
}

/// The two workers.
pub struct Pipeline {
    statics: Latest<Request, Published>,
    redundancy: Latest<RedundancyRequest, Published>,
}

impl Pipeline {
    /// Starts both worker threads.
    ///
    /// # Errors
    /// The operating system refused a thread.
    pub fn spawn(wake: &Wake) -> Result<Self, crate::ui::worker::SpawnError> {
        Ok(Self {
            statics: Latest::spawn(
                "recompute",
                wake.clone(),
                run_statics,
                |r: &Request, message| Published::Panicked {
                    revision: r.revision,
                    stage: "recompute",
                    message,
                },
            )?,
            redundancy: Latest::spawn(
                "redundancy",
                wake.clone(),
                run_redundancy,
                |r: &RedundancyRequest, message| Published::Panicked {
                    revision: r.revision,
                    stage: "redundancy",
                    message,
                },
            )?,
        })
    }

    /// Asks for stage 1 of `request` (replacing a request not started yet).
    pub fn submit(&self, request: Request) {
        self.statics.submit(request);
    }

    /// Asks for the redundancy analysis (after the statics of the same revision).
    pub fn submit_redundancy(&self, request: RedundancyRequest) {
        self.redundancy.submit(request);
    }

    /// The statics worker's messages since the last call, waiting at most `budget` for
    /// one that `done` accepts.
    #[must_use]
    pub fn wait_statics(
        &self,
        budget: Duration,
        done: impl Fn(&Published) -> bool,
    ) -> Vec<Published> {
        self.statics.wait_for(budget, done)
    }

    /// The redundancy worker's messages since the last call, waiting at most `budget`
    /// for one that `done` accepts.
    #[must_use]
    pub fn wait_redundancy(
        &self,
        budget: Duration,
        done: impl Fn(&Published) -> bool,
    ) -> Vec<Published> {
        self.redundancy.wait_for(budget, done)
    }
}

fn run_statics(r: &Request, stage: &Stage<'_, Published>) {
    let revision = r.revision;
    statics_stages(r, stage);
    stage.publish(Published::Finished { revision });
}

fn statics_stages(r: &Request, stage: &Stage<'_, Published>) {
    let servo = if r.valid {
        let start = Instant::now();
        // The workflow's stage 1 without the redundancy (the other worker's stage).
        let options = EvaluateOptions {
            redundancy: None,
            ..EvaluateOptions::statics(&r.limits)
        };
        let result = crate::analysis::statics(&r.design, &r.reference, &options).map(|s| {
            let band = crate::ui::plots::ReferenceBand::new(
                &r.reference,
                &s.analysis.curves.opening_pct,
                r.limits.mixability_max_mm_s,
            );
            Box::new(StaticsOutput {
                servo: s.servo,
                design: r.design.clone(),
                analysis: s.analysis,
                band,
            })
        });
        let servo = result.as_ref().ok().map(|s| s.servo);
        stage.publish(Published::Statics {
            revision: r.revision,
            result,
            elapsed: start.elapsed(),
        });
        servo
    } else {
        None
    };
    if let Some(servo) = servo {
        model_stages(r, &servo, stage);
    }
    // The marks follow once the design is quiet: a drag's next curves never wait.
    if !stage.settle(r.quiet) {
        return;
    }
    let start = Instant::now();
    let Some(marks) = crate::ui::marks::invalid_marks(&r.design, &|| stage.superseded()) else {
        return;
    };
    stage.publish(Published::Marks {
        revision: r.revision,
        marks: Arc::new(marks),
        elapsed: start.elapsed(),
    });
}

/// The test bench's model and the flow test's prediction (a few solves each).
fn model_stages(r: &Request, servo: &Servo, stage: &Stage<'_, Published>) {
    if let Some(m) = &r.measured
        && !stage.superseded()
    {
        let result = model_at_measured(servo, m).map(|model| {
            let errors = model_errors(m, &model);
            let asymptotic = m.p1_pa.as_ref().zip(m.p2_pa.as_ref()).and_then(|(p1, p2)| {
                fit_asymptotes(
                    &m.opening_m(servo.valve.x_max_m),
                    p1,
                    p2,
                    servo.supply_pa,
                    servo.return_pa,
                )
                .ok()
            });
            Box::new(BenchOutput {
                model,
                errors,
                asymptotic,
            })
        });
        stage.publish(Published::Bench {
            revision: r.revision,
            result,
        });
    }
    if let Some(t) = &r.flow_test
        && !stage.superseded()
    {
        let tolerance = crate::units::mm_s_to_m_s(r.limits.mixability_max_mm_s);
        let result =
            crate::analysis::bench::flow_test::speed_from_flow(servo, t, &r.reference, tolerance)
                .map(Box::new);
        stage.publish(Published::FlowTest {
            revision: r.revision,
            result,
        });
    }
}

fn run_redundancy(r: &RedundancyRequest, stage: &Stage<'_, Published>) {
    if !stage.settle(r.quiet) {
        return;
    }
    let start = Instant::now();
    let result = crate::analysis::redundancy::redundancy(&r.design, &r.options).map(Box::new);
    let reachable = crate::analysis::dynamics::reachable::reachable(&r.design)
        .map(|x| Box::new(crate::ui::reachable_view::ReachableView::new(x)));
    stage.publish(Published::Redundancy {
        revision: r.revision,
        result,
        reachable,
        elapsed: start.elapsed(),
    });
}
