//! A test-only hook: makes the decision give wrong answers, so that tests can show the audit
//! catches them. Off unless a test turns it on (per thread).

use crate::check::{StepTrace, Verdict, Witness, WitnessPoint};
use std::cell::Cell;

/// A wrong answer the decision can be made to give.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corruption {
    /// Every verified step becomes `refuted`, with a witness at the point of its `f64`
    /// evaluation (where the step holds).
    RefuteVerified,
    /// Every refuted step becomes `verified` (its witness dropped).
    VerifyRefuted,
}

thread_local! {
    static CORRUPT: Cell<Option<Corruption>> = const { Cell::new(None) };
}

/// Turns the corruption on (or off, with `None`) for the decisions made on this thread.
#[doc(hidden)]
pub fn corrupt_decisions(kind: Option<Corruption>) {
    CORRUPT.with(|c| c.set(kind));
}

/// Applies the corruption in force to a decided step (nothing when none is).
pub(crate) fn apply(tr: &mut StepTrace) {
    let Some(kind) = CORRUPT.with(|c| c.get()) else {
        return;
    };
    match (kind, tr.verdict) {
        (Corruption::RefuteVerified, Verdict::Verified) => {
            let shown = tr
                .float
                .as_ref()
                .map(|f| f.at.coordinates().to_vec())
                .unwrap_or_default();
            tr.verdict = Verdict::Refuted;
            tr.message = "(corrupted) the step fails at the witness point".into();
            tr.witness = Some(Witness {
                point: shown.clone(),
                lhs: String::new(),
                rhs: String::new(),
                residual: String::new(),
                angles: Vec::new(),
                math: Default::default(),
                exact_point: WitnessPoint {
                    shown,
                    degrees: Vec::new(),
                },
            });
        }
        (Corruption::VerifyRefuted, Verdict::Refuted) => {
            tr.verdict = Verdict::Verified;
            tr.message = "(corrupted) the step holds".into();
            tr.witness = None;
        }
        _ => {}
    }
}
