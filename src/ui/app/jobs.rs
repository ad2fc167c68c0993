//! The background work of the window: the recompute worker (stage 1 of the workflow),
//! the closed-loop job (stage 2), the sweep; the spec sheet that joins them; pins.

#[allow(clippy::wildcard_imports)]
use super::*;

impl DesignerApp {
    /// The closed-loop job key of the current design, if it is valid.
    #[must_use]
    pub fn closed_loop_key(&self) -> Option<JobKey> {
        self.errors.is_none().then(|| JobKey {
            design: self.design.clone(),
            settings: self.settings.closed_loop.clone(),
        })
    }

    /// The closed-loop result of the current design and settings, once finished.
    #[must_use]
    pub fn closed_loop_result(&self) -> Option<&ClosedLoopOutput> {
        self.closed_loop_key()
            .and_then(|k| self.closed_loop.current(&k))
    }

    pub(super) fn update_spec(&mut self) {
        let Some(r) = &self.results else {
            self.spec_items.clear();
            return;
        };
        let cl = self
            .closed_loop
            .last
            .as_ref()
            .filter(|(k, _)| k.design == r.design)
            .map(|(_, o)| &o.main);
        self.spec_items = crate::analysis::spec_sheet(
            &self.settings.limits,
            &r.design,
            &r.analysis,
            cl,
            r.redundancy.as_ref(),
        );
    }

    pub(super) fn pin(&mut self) {
        let bode = self.closed_loop_result().map(|o| o.main.points.clone());
        let Some(results) = &self.results else { return };
        let k = self.pins.len();
        self.pins.push(Pin {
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
        if self.errors.is_some() {
            self.fail("fix the invalid values before sweeping");
            return;
        }
        let wake = self.wake.clone();
        let tolerance = crate::units::mm_s_to_m_s(self.settings.limits.mixability_max_mm_s);
        self.sweep.start(
            &self.design,
            self.reference.clone(),
            self.settings.sweep,
            tolerance,
            wake,
        );
    }

    /// Validates the design and, when it or the reference or the limits changed, starts
    /// stage 1 of the workflow (the static analysis) on a worker and waits for it up to
    /// the frame budget; a longer one arrives on a later frame while the plots show the
    /// previous result greyed.
    pub fn refresh(&mut self) {
        if let Some(done) = self.compute.as_ref().and_then(Job::poll) {
            self.compute = None;
            self.accept(done);
        }
        let seized = self
            .settings
            .redundancy
            .seized_at_m(self.design.stroke.x_max_mm);
        if self.requested.as_ref() == Some(&self.design) && self.requested_seized == seized {
            return;
        }
        self.requested = Some(self.design.clone());
        self.requested_seized = seized;
        if let Err(e) = self.design.validate() {
            self.errors = Some(e);
            return;
        }
        self.errors = None;
        let design = self.design.clone();
        let reference = self.reference.clone();
        let mut options = crate::analysis::EvaluateOptions::statics(&self.settings.limits);
        if let Some(r) = &mut options.redundancy {
            r.seized_at_m = seized;
        }
        let started = Job::spawn("recompute", 1, self.wake.clone(), move |_| {
            let start = std::time::Instant::now();
            crate::analysis::statics(&design, &reference, &options)
                .map(|s| Recomputed {
                    design,
                    analysis: s.analysis,
                    redundancy: s.redundancy,
                    elapsed: start.elapsed(),
                })
                .map_err(|e| e.to_string())
        });
        match started {
            Ok(job) => match job.wait(self.compute_budget) {
                Some(done) => {
                    self.compute = None;
                    self.accept(done);
                }
                // Replaces (and so cancels) an older request still computing.
                None => self.compute = Some(job),
            },
            Err(e) => self.fail(e),
        }
    }

    pub(super) fn accept(&mut self, done: Result<Recomputed, String>) {
        match done {
            Ok(r) => {
                self.timings.recompute_ms = r.elapsed.as_secs_f64() * 1e3;
                self.results = Some(Results {
                    design: r.design,
                    analysis: r.analysis,
                    redundancy: r.redundancy,
                });
            }
            Err(e) => self.fail(format!("analysis failed: {e}")),
        }
    }
}
