//! Moving a check's results to other lines: when lines are inserted or deleted above a
//! statement, its reduced check says the same things at other line numbers, so the cached
//! result is re-used with every line number it holds mapped to the line's new place. The
//! numbers are all data: fields (a step's line, the line it is checked against, a warning's
//! line, a hint's place, a diagnostic's position) and the line references of the checker's
//! messages ([`Message`]'s parts `line 12`, `lines 3, 5 and 9`); no text is read. A line number
//! the map does not know makes the move fail, and the statement is checked again.
//!
//! The byte spans of parsed expressions (a step side's `StepSide::expr`, a context's formulas) are the
//! first check's: the server reads none of them.

use crate::check::{Context, HintKind, StepTrace, SyntaxError, Warning};
use crate::lang::{Message, SourceDiagnostic};

/// Where each line of one check is now: the lines it kept, in order, at their old and their
/// new places.
#[derive(Debug)]
pub struct LineMap {
    /// `(old, new)`, ascending in both.
    pairs: Vec<(usize, usize)>,
}

impl LineMap {
    /// The map that sends `old[i]` to `new[i]`; `old` and `new` ascending and of one length.
    pub fn new(old: &[usize], new: &[usize]) -> LineMap {
        LineMap {
            pairs: old.iter().copied().zip(new.iter().copied()).collect(),
        }
    }

    /// The new places of the map's lines, ascending.
    pub fn new_lines(&self) -> Vec<usize> {
        self.pairs.iter().map(|&(_, b)| b).collect()
    }

    /// Whether every line stays where it is.
    #[cfg(test)]
    fn is_identity(&self) -> bool {
        self.pairs.iter().all(|(a, b)| a == b)
    }

    /// The new place of the old line `line`, if it is one of the map's.
    pub fn line(&self, line: usize) -> Option<usize> {
        self.pairs
            .binary_search_by_key(&line, |&(a, _)| a)
            .ok()
            .map(|i| self.pairs[i].1)
    }

    /// A message with the lines it cites mapped.
    pub fn message(&self, m: &Message) -> Option<Message> {
        m.map_lines(|l| self.line(l))
    }

    /// A diagnostic moved: its line and the lines its message cites (the quoted source line
    /// stays as it is).
    pub fn diagnostic(&self, d: &SourceDiagnostic) -> Option<SourceDiagnostic> {
        let mut d = d.clone();
        d.at.line = self.line(d.at.line)?;
        d.message = self.message(&d.message)?;
        Some(d)
    }

    /// A step moved.
    pub fn step(&self, t: &StepTrace) -> Option<StepTrace> {
        let mut t = t.clone();
        t.line = self.line(t.line)?;
        t.against_line = self.line(t.against_line)?;
        for l in &mut t.across {
            *l = self.line(*l)?;
        }
        t.message = self.message(&t.message)?;
        if let Some(r) = &t.recovery {
            t.recovery = Some(self.message(r)?);
        }
        if let Some(d) = &t.diagnostic {
            t.diagnostic = Some(self.diagnostic(d)?);
        }
        for h in &mut t.hints {
            match &mut h.kind {
                HintKind::Sign {
                    place: Some(place), ..
                } => place.line = self.line(place.line)?,
                HintKind::VariableSlip { line, .. } => *line = self.line(*line)?,
                _ => {}
            }
        }
        Some(t)
    }

    /// A warning moved.
    pub fn warning(&self, w: &Warning) -> Option<Warning> {
        Some(Warning {
            line: self.line(w.line)?,
            column: w.column,
            message: self.message(&w.message)?,
            rendered: self.diagnostic(&w.rendered)?,
        })
    }

    /// A syntax error moved (the parser's messages cite no lines).
    pub fn syntax(&self, e: &SyntaxError) -> Option<SyntaxError> {
        Some(SyntaxError {
            line: self.line(e.line)?,
            column: e.column,
            message: e.message.clone(),
            rendered: self.diagnostic(&e.rendered)?,
        })
    }

    /// A scene-setting statement moved.
    pub fn context(&self, c: &Context) -> Option<Context> {
        let mut c = c.clone();
        c.line = self.line(c.line)?;
        Some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{Diagnostic, Span};

    fn map() -> LineMap {
        LineMap::new(&[3, 5, 9, 12], &[4, 6, 11, 14])
    }

    #[test]
    fn a_messages_line_references_are_moved_and_its_words_left_alone() {
        let m = map();
        let said = Message::text("`line 3` is used by the assumption of ")
            .line(12)
            .and(", which is in force");
        let moved = m.message(&said).unwrap_or_default();
        assert_eq!(
            moved.as_str(),
            "`line 3` is used by the assumption of line 14, which is in force"
        );
        assert_eq!(moved.parts()[1], crate::lang::Part::Line(14));
        let many = Message::text("under the substitutions of ")
            .lines(&[9, 3, 5])
            .and(" this");
        assert_eq!(
            m.message(&many).map(|x| x.to_string()).as_deref(),
            Some("under the substitutions of lines 4, 6 and 11 this")
        );
        // Numbers in words are not lines; a line the map does not know fails the move.
        let words = Message::text("this line has 12 terms");
        assert_eq!(m.message(&words), Some(words.clone()));
        assert_eq!(m.message(&Message::text("of ").line(4)), None);
    }

    #[test]
    fn a_diagnostic_moves_its_position_and_keeps_its_source() {
        let m = map();
        let src = "a\nb\nc\nd\nclaim line 3 = x\n";
        let at = src.find("line").unwrap_or(0);
        let d = SourceDiagnostic::at(
            "t.proof",
            src,
            Span::new(at, at + 4),
            Message::text("this depends on ").line(3),
        );
        assert_eq!(
            d.to_string(),
            "t.proof:5:7: this depends on line 3\n  claim line 3 = x\n        ^^^^"
        );
        let moved = m.diagnostic(&d).map(|d| d.to_string());
        assert_eq!(
            moved.as_deref(),
            Some("t.proof:6:7: this depends on line 4\n  claim line 3 = x\n        ^^^^")
        );
        let unknown = SourceDiagnostic::new(
            "t.proof",
            "\n\n\n\n\n\nx",
            &Diagnostic::new(Span::new(6, 7), "x"),
        );
        assert_eq!(m.diagnostic(&unknown), None);
        assert!(LineMap::new(&[1, 2], &[1, 2]).is_identity());
        assert!(!m.is_identity());
    }
}
