//! Undo/redo of design edits. A slider drag is one edit: changes are committed when no
//! pointer button is held.

use crate::design::Design;

/// Most undo steps kept.
const MAX_STEPS: usize = 200;

/// Undo and redo stacks around the last committed design.
#[derive(Clone, Debug)]
pub struct History {
    undo: Vec<Design>,
    redo: Vec<Design>,
    committed: Design,
}

impl History {
    /// A history starting at `design`, with nothing to undo.
    #[must_use]
    pub fn new(design: Design) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            committed: design,
        }
    }

    /// Records `current` as one edit if it differs from the last committed design.
    pub fn commit(&mut self, current: &Design) {
        if *current != self.committed {
            let previous = std::mem::replace(&mut self.committed, current.clone());
            self.undo.push(previous);
            if self.undo.len() > MAX_STEPS {
                self.undo.remove(0);
            }
            self.redo.clear();
        }
    }

    /// Steps back: returns the design to show, or `None` with nothing to undo.
    pub fn undo(&mut self, current: &Design) -> Option<Design> {
        self.commit(current);
        let previous = self.undo.pop()?;
        let now = std::mem::replace(&mut self.committed, previous.clone());
        self.redo.push(now);
        Some(previous)
    }

    /// Steps forward again after an undo.
    pub fn redo(&mut self, current: &Design) -> Option<Design> {
        if *current != self.committed {
            // A new edit since the undo: there is nothing to redo any more.
            self.commit(current);
            return None;
        }
        let next = self.redo.pop()?;
        let now = std::mem::replace(&mut self.committed, next.clone());
        self.undo.push(now);
        Some(next)
    }

    /// True when there is something to undo (including an uncommitted edit).
    #[must_use]
    pub fn can_undo(&self, current: &Design) -> bool {
        !self.undo.is_empty() || *current != self.committed
    }

    /// True when there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::presets;

    #[test]
    fn undo_redo_round_trip() {
        let a = presets::default_design();
        let mut b = a.clone();
        b.slot.small_base_mm = 0.9;
        let mut c = b.clone();
        c.flow.cq = 0.8;
        let mut h = History::new(a.clone());
        h.commit(&b);
        h.commit(&c);
        assert_eq!(h.undo(&c), Some(b.clone()));
        assert_eq!(h.undo(&b), Some(a.clone()));
        assert_eq!(h.undo(&a), None);
        assert_eq!(h.redo(&a), Some(b.clone()));
        assert_eq!(h.redo(&b), Some(c.clone()));
        assert!(!h.can_redo());
        // An uncommitted edit is undone first.
        let mut d = c.clone();
        d.jack.load_n = 100.0;
        assert_eq!(h.undo(&d), Some(c));
    }
}
