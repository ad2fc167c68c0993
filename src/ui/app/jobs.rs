//! The background work of the window: the recompute pipeline (stage 1 of the workflow,
//! curves first, then the slider marks, the test bench's model, the flow test and the
//! redundancy analysis), the closed-loop job (stage 2), the sweep; the spec sheet that
//! joins them; pins. Every result is tagged with the [`Revision`] it was computed for.

use super::{
    Arc, ClosedLoopOutput, DesignerApp, Duration, JobKey, Pin, Results, palette, spec_panel,
};
use crate::ui::recompute::{Published, RedundancyRequest, Request, Revision};
use crate::ui::store::{Inputs, SpecKey};

impl DesignerApp {
    /// While the corners are shown, computes them for the design in the window once (a
    /// run started for it, finished or failed, is not started again); not while the
    /// design's values are invalid.
    pub(super) fn follow_corners(&mut self) {
        let s = &self.store;
        let corners = &self.tools.corners;
        let tried = corners.started_for.as_ref() == Some(&s.design);
        if !self.tools.corners_shown || tried || corners.running.is_some() || s.errors.is_some() {
            return;
        }
        let (design, limits) = (s.design.clone(), s.settings.limits.clone());
        let (reference, template) = (s.reference.clone(), s.template.clone());
        self.tools
            .corners
            .start_corners(&design, &limits, reference, template, self.wake.clone());
    }

    /// Compares the current design with a pin, a preset, a file or its adapted valve on
    /// a worker (SPEC §17); a design that cannot be loaded, or an invalid current one, is
    /// named in the error banner and nothing else changes.
    pub(super) fn start_compare(&mut self, with: crate::ui::panels::compare::CompareWith) {
        use crate::ui::panels::compare::{CompareInputs, CompareWith};
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before comparing");
            return;
        }
        let current = self.store.design.clone();
        let other = match &with {
            CompareWith::Pin(k) => match self.store.pins.get(*k) {
                Some(p) => Ok(p.design.clone()),
                None => Err(format!("no pin {k}")),
            },
            CompareWith::Preset(name) => {
                crate::design::presets::load(name).map_err(|e| e.to_string())
            }
            CompareWith::File(path) => {
                crate::io::design::load(&crate::io::design::DesignSource::File(path.clone()))
                    .map_err(|e| e.to_string())
            }
            CompareWith::Adapted => {
                let mut adapted = current.clone();
                adapted.adapt_chamber2_to_jack();
                adapted.name = format!("{} (adapted)", current.name);
                Ok(adapted)
            }
        };
        let sides = match (with, other) {
            (_, Err(e)) => {
                self.fail(format!("cannot compare: {e}"));
                return;
            }
            (CompareWith::Adapted, Ok(adapted)) => (current.clone(), adapted, CompareWith::Adapted),
            (with, Ok(other)) => (other, current.clone(), with),
        };
        let inputs = CompareInputs {
            reference: self.store.reference.clone(),
            template: self.store.template.clone(),
            limits: self.store.settings.limits.clone(),
        };
        self.tools
            .compare
            .start_compare(&current, sides, inputs, self.wake.clone());
    }

    /// The inputs' revision: "is this result current?" is `result.revision ==
    /// app.revision()`, for every tab.
    #[must_use]
    pub fn revision(&self) -> Revision {
        self.store.revision
    }

    /// True while a stage of the current revision has not arrived (the worker wakes the
    /// window when it does).
    #[must_use]
    pub fn computing(&self) -> bool {
        self.store.errors.is_none()
            && self.store.results.as_ref().is_none_or(|r| {
                r.revision != self.store.revision || r.current_redundancy().is_none()
            })
    }

    /// The closed-loop job key of the current design, if it is valid.
    #[must_use]
    pub fn closed_loop_key(&self) -> Option<JobKey> {
        self.store.errors.is_none().then(|| JobKey {
            design_revision: self.store.revision.design,
            settings: self.store.settings.closed_loop.clone(),
            mode: self
                .store
                .settings
                .closed_loop
                .mode
                .map(|m| m.servo_mode(&self.store.design, self.seized_at_m())),
        })
    }

    /// The closed-loop result of the current design and settings, once finished.
    #[must_use]
    pub fn closed_loop_result(&self) -> Option<&ClosedLoopOutput> {
        self.tools.closed_loop.result_for(
            self.store.revision.design,
            Some(&self.store.settings.closed_loop),
        )
    }

    /// The last closed-loop result of the shown results' design (whatever its settings).
    pub(super) fn closed_loop_of_results(&self) -> Option<&ClosedLoopOutput> {
        let r = self.store.results.as_ref()?;
        self.tools.closed_loop.result_for(r.revision.design, None)
    }

    /// Rebuilds the spec sheet's rows when what they join changed (a stage or the
    /// closed loop arrived, the limits changed): a comparison per frame, never a rebuild.
    pub(super) fn refresh_spec(&mut self) {
        let key = SpecKey {
            results: self
                .store
                .results
                .as_ref()
                .map(|r| (r.revision, r.redundancy.as_ref().map(|(rev, _)| *rev))),
            closed_loop: self.tools.closed_loop.finished,
            limits: self.store.settings.limits.clone(),
        };
        if self.store.spec_key.as_ref() != Some(&key) {
            self.update_spec();
            self.store.spec_key = Some(key);
        }
    }

    fn update_spec(&mut self) {
        let Some(r) = &self.store.results else {
            self.store.spec_items.clear();
            self.store.manufacturing_warnings.clear();
            self.store.jack_check = None;
            self.store.spec_view = spec_panel::SpecView::default();
            return;
        };
        let cl = self.closed_loop_of_results().map(|o| &o.main);
        self.store.spec_items = crate::analysis::spec_sheet(
            &self.store.settings.limits,
            &r.design,
            &r.analysis,
            cl,
            r.current_redundancy(),
        );
        let inputs = crate::ui::panels::to_pass::to_pass_inputs(&self.store);
        if let Some(found) = self.tools.to_pass.current(&r.design, &inputs) {
            for item in &mut self.store.spec_items {
                item.to_pass = found
                    .items
                    .iter()
                    .find(|(id, _)| *id == item.id)
                    .map(|(_, t)| t.clone());
            }
        }
        self.store.spec_view = spec_panel::SpecView::new(&self.store.spec_items);
        self.store.manufacturing_warnings =
            self.store.settings.limits.manufacturing.check(&r.design);
        self.store.jack_check = Some(crate::analysis::statics::jack_sizing::jack_check(
            &r.design,
            &r.analysis.figures,
            &self.store.settings.limits,
        ));
    }

    pub(super) fn pin(&mut self) {
        let bode = self.closed_loop_result().map(|o| o.main.points.clone());
        let Some(results) = &self.store.results else {
            return;
        };
        let k = self.store.pins.len();
        self.store.pins.push(Pin {
            name: format!("{} #{}", results.design.name, k + 1),
            visible: true,
            color: palette::PINS[k % palette::PINS.len()],
            design: results.design.clone(),
            curves: results.analysis.curves.clone(),
            load_speed: results.analysis.load_speed.clone(),
            bode,
        });
        self.info("pinned the current design");
    }

    pub(super) fn start_sweep(&mut self) {
        if self.store.errors.is_some() {
            self.fail("fix the invalid values before sweeping");
            return;
        }
        let inputs = crate::ui::tools::sweep::SweepInputs {
            reference: self.store.reference.clone(),
            template: self.store.template.clone(),
            limits: self.store.settings.limits.clone(),
        };
        self.tools.sweep.start_sweep(
            &self.store.design,
            inputs,
            self.store.settings.sweep,
            self.wake.clone(),
        );
    }

    /// Where the Redundancy tab seizes the main spool (m), within the current stroke.
    fn seized_at_m(&self) -> Option<f64> {
        self.store
            .settings
            .redundancy
            .seized_at_m(self.store.design.stroke.x_max_mm)
    }

    /// The inputs besides the design that a stage-1 result depends on.
    fn inputs(&self) -> Inputs {
        Inputs {
            limits: self.store.settings.limits.clone(),
            reference: Arc::as_ptr(&self.store.reference) as usize,
            seized_at_m: self.seized_at_m(),
            measured: self.tools.bench.measured_revision(),
            flow_test: self.tools.flow_test.test_revision(),
        }
    }

    /// Bumps the revision when the design or an input changed; then asks the pipeline for
    /// it and waits up to the frame budget for its curves (a longer recompute arrives on
    /// a later frame while the plots show the previous result greyed). Collects every
    /// stage that arrived.
    pub fn refresh(&mut self) {
        if self.store.requested_design.as_ref() != Some(&self.store.design) {
            self.store.revision.design += 1;
            self.store.requested_design = Some(self.store.design.clone());
            self.store.errors = self.store.design.validate().err();
        }
        let inputs = self.inputs();
        if self.store.requested_inputs.as_ref() != Some(&inputs) {
            self.store.revision.inputs += 1;
            self.store.requested_inputs = Some(inputs);
        }
        let mut wait_for = None;
        if self.store.requested != Some(self.store.revision) {
            self.store.requested = Some(self.store.revision);
            let valid = self.store.errors.is_none();
            self.pipeline_submit(Request {
                revision: self.store.revision,
                design: self.store.design.clone(),
                valid,
                reference: self.store.reference.clone(),
                limits: self.store.settings.limits.clone(),
                measured: self.tools.bench.measured_shared(),
                flow_test: self.tools.flow_test.test_shared(),
                quiet: self.quiet(false),
            });
            wait_for = valid.then_some(self.store.revision);
        }
        let deadline = std::time::Instant::now() + self.budget.compute;
        let left = || deadline.saturating_duration_since(std::time::Instant::now());
        let statics_of = |want: Revision| move |m: &Published| matches!(m, Published::Statics { revision, .. } if *revision == want);
        let finished_of = |want: Revision| move |m: &Published| matches!(m, Published::Finished { revision } if *revision == want);
        let redundancy_of = |want: Revision| move |m: &Published| matches!(m, Published::Redundancy { revision, .. } if *revision == want);
        let Some(pipeline) = &self.pipeline else {
            return;
        };
        // The curves of a new revision are drawn in the frame that asked, when the
        // worker makes it within the budget.
        let mut arrived = match wait_for {
            Some(r) => pipeline.wait_statics(left(), statics_of(r)),
            None => pipeline.wait_statics(Duration::ZERO, |_| false),
        };
        arrived.extend(pipeline.wait_redundancy(Duration::ZERO, |_| false));
        for message in arrived {
            self.accept(message);
        }
        // Tests (and screenshots) wait for every stage of the revision in its frame.
        if self.budget.every_stage && wait_for.is_some() {
            let r = self.store.revision;
            let Some(pipeline) = &self.pipeline else {
                return;
            };
            // A stage may have come with the curves already (drained with them).
            let mut more = if self.statics_finished == Some(r) {
                Vec::new()
            } else {
                pipeline.wait_statics(left(), finished_of(r))
            };
            let results = self.store.results.as_ref();
            let computed = results.is_some_and(|x| x.revision == r);
            if computed && self.redundancy_arrived != Some(r) {
                more.extend(pipeline.wait_redundancy(left(), redundancy_of(r)));
            }
            for message in more {
                self.accept(message);
            }
        }
    }

    fn pipeline_submit(&mut self, request: Request) {
        if self.pipeline.is_none() {
            match crate::ui::recompute::Pipeline::spawn(&self.wake) {
                Ok(p) => self.pipeline = Some(p),
                Err(e) => {
                    self.fail(e.to_string());
                    return;
                }
            }
        }
        if let Some(p) = &self.pipeline {
            p.submit(request);
        }
    }

    /// The redundancy stage's result and the reachable domain's, of `revision`: kept with
    /// the results when they are still that revision's, their errors said on their tabs.
    fn redundancy_stage(
        &mut self,
        revision: Revision,
        result: Result<
            Box<crate::analysis::redundancy::Redundancy>,
            crate::analysis::redundancy::RedundancyError,
        >,
        reachable: Result<
            Box<crate::ui::reachable_view::ReachableView>,
            crate::analysis::redundancy::RedundancyError,
        >,
        elapsed: Duration,
    ) {
        self.redundancy_arrived = Some(revision);
        self.store.timings.redundancy_ms = elapsed.as_secs_f64() * 1e3;
        let Some(r) = self
            .store
            .results
            .as_mut()
            .filter(|r| r.revision == revision)
        else {
            return;
        };
        match reachable {
            Ok(v) => {
                r.reachable = Some((revision, *v));
                self.store.reachable_message = None;
            }
            Err(e) => {
                r.reachable = None;
                self.store.reachable_message = Some(format!("reachable domain: {e}"));
            }
        }
        match result {
            Ok(red) => {
                r.redundancy = Some((revision, *red));
                self.store.redundancy_message = None;
            }
            Err(e) => {
                r.redundancy = None;
                self.store.redundancy_message = Some(format!("redundancy analysis: {e}"));
            }
        }
    }

    /// Takes one finished stage: kept when it is of the current revision (the statics
    /// also when newer than the shown ones: the last valid result), dropped otherwise.
    pub(super) fn accept(&mut self, message: Published) {
        let now = self.store.revision;
        match message {
            Published::Statics {
                revision,
                result,
                elapsed,
            } => {
                self.store.timings.statics_ms = elapsed.as_secs_f64() * 1e3;
                let newer = self
                    .store
                    .results
                    .as_ref()
                    .is_none_or(|r| r.revision != revision);
                match result {
                    Ok(s) if newer => {
                        // The redundancy of the previous result stays shown (greyed) until
                        // this one's arrives.
                        let (redundancy, reachable) = self
                            .store
                            .results
                            .take()
                            .map_or((None, None), |r| (r.redundancy, r.reachable));
                        self.store.results = Some(Results {
                            revision,
                            design: s.design,
                            servo: s.servo,
                            analysis: s.analysis,
                            band: s.band,
                            redundancy,
                            reachable,
                        });
                        if revision == now {
                            self.submit_redundancy(revision);
                        }
                    }
                    // An older revision's result or error: a newer one is on its way.
                    Ok(_) => {}
                    Err(e) => {
                        if revision == now {
                            self.fail(format!("analysis failed: {e}"));
                        }
                    }
                }
            }
            Published::Redundancy {
                revision,
                result,
                reachable,
                elapsed,
            } => self.redundancy_stage(revision, result, reachable, elapsed),
            Published::Marks {
                revision,
                marks,
                elapsed,
            } => {
                self.store.timings.marks_ms = elapsed.as_secs_f64() * 1e3;
                if revision.design == now.design {
                    self.store.marks = Some(marks);
                }
            }
            Published::Bench { revision, result } => {
                if revision == now {
                    self.tools.bench.model_arrived(result.map(|b| *b));
                }
            }
            Published::Finished { revision } => self.statics_finished = Some(revision),
            Published::Panicked {
                revision,
                stage,
                message,
            } => {
                if stage == "redundancy" {
                    self.redundancy_arrived = Some(revision);
                } else {
                    self.statics_finished = Some(revision);
                }
                self.fail(format!(
                    "the {stage} worker stopped on an internal error (the previous results stay): {message}"
                ));
            }
            Published::FlowTest { revision, result } => {
                if revision == now {
                    self.tools.flow_test.prediction_arrived(result.map(|p| *p));
                }
            }
        }
    }

    /// How long the design must stay unchanged before a later stage starts: none when a
    /// frame waits for every stage (tests, screenshots) or the stage is what the shown
    /// tab is about; else [`LATER_STAGES_QUIET`], so that a drag's curves have the cores.
    pub(super) fn quiet(&self, shown: bool) -> Duration {
        if self.budget.every_stage || shown {
            Duration::ZERO
        } else {
            LATER_STAGES_QUIET
        }
    }

    fn submit_redundancy(&self, revision: Revision) {
        let Some(p) = &self.pipeline else { return };
        p.submit_redundancy(RedundancyRequest {
            revision,
            design: self.store.design.clone(),
            options: crate::analysis::redundancy::RedundancyOptions {
                seized_at_m: self.seized_at_m(),
                one_body_max_load_n: crate::units::dan_to_n(
                    self.store.settings.limits.one_body_max_load_dan,
                ),
                ..crate::analysis::redundancy::RedundancyOptions::default()
            },
            quiet: self.quiet(self.store.settings.tab == crate::ui::Tab::Redundancy),
        });
    }
}

/// How long the design must stay unchanged (a slider at rest) before the slider marks and,
/// off the Redundancy tab, the redundancy analysis start: a frame and a half at 60 Hz.
const LATER_STAGES_QUIET: Duration = Duration::from_millis(25);
