//! Moving a check's results to other lines: when lines are inserted or deleted above a
//! statement, its reduced check says the same things at other line numbers, so the cached
//! result is re-used with every line number it holds mapped to the line's new place. The
//! numbers are in fields (a step's line, the line it is checked against, a warning's line, a
//! hint's place) and in the checker's words: `line 12`, `lines 3, 5 and 9`, and the head
//! `PATH:LINE:COL:` of a rendered diagnostic. Words inside backticks quote the document and are
//! left alone. A line number the map does not know makes the move fail, and the statement is
//! checked again.
//!
//! The byte spans of parsed expressions (`StepTrace::lhs_expr`, a context's formulas) are the
//! first check's: the server reads none of them.

use crate::check::{Context, HintKind, StepTrace, SyntaxError, Warning};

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

    /// `text` with the line numbers of the checker's words mapped: `line N` and
    /// `lines N, M and K` outside backticks.
    pub fn words(&self, text: &str) -> Option<String> {
        let mut out = String::with_capacity(text.len());
        let mut quoted = false;
        let mut prev: Option<char> = None;
        let mut rest = text;
        'scan: while let Some(c) = rest.chars().next() {
            if c == '`' {
                quoted = !quoted;
            }
            let boundary = !prev.is_some_and(|p| p.is_alphanumeric() || p == '_');
            if !quoted && boundary && (c == 'l') {
                for (word, many) in [("lines ", true), ("line ", false)] {
                    let Some(after) = rest.strip_prefix(word) else {
                        continue;
                    };
                    let Some((mapped, len)) = self.numbers(after, many) else {
                        if after.starts_with(|d: char| d.is_ascii_digit()) {
                            // A line number the map does not know.
                            return None;
                        }
                        continue;
                    };
                    out.push_str(word);
                    out.push_str(&mapped);
                    rest = &after[len..];
                    prev = mapped.chars().next_back();
                    continue 'scan;
                }
            }
            out.push(c);
            prev = Some(c);
            rest = &rest[c.len_utf8()..];
        }
        Some(out)
    }

    /// The list of line numbers at the start of `s` (one, or for `many` also `N, M and K`),
    /// mapped, and the bytes it takes; `None` when `s` does not start with a number or the
    /// map does not know one.
    fn numbers(&self, s: &str, many: bool) -> Option<(String, usize)> {
        let mut out = String::new();
        let mut at = 0;
        loop {
            let digits = s[at..].bytes().take_while(u8::is_ascii_digit).count();
            if digits == 0 {
                return None;
            }
            let n: usize = s[at..at + digits].parse().ok()?;
            out.push_str(&self.line(n)?.to_string());
            at += digits;
            if !many {
                return Some((out, at));
            }
            let sep = [", ", " and "].into_iter().find(|sep| {
                s[at..]
                    .strip_prefix(sep)
                    .is_some_and(|r| r.starts_with(|d: char| d.is_ascii_digit()))
            });
            match sep {
                Some(sep) => {
                    out.push_str(sep);
                    at += sep.len();
                }
                None => return Some((out, at)),
            }
        }
    }

    /// A rendered diagnostic of `path` with its head lines `PATH:LINE:COL: message` mapped
    /// (the line and the message's words); the quoted source lines stay as they are.
    pub fn rendered(&self, path: &str, text: &str) -> Option<String> {
        let mut out = Vec::new();
        for l in text.split('\n') {
            let Some(rest) = l.strip_prefix(path).and_then(|r| r.strip_prefix(':')) else {
                out.push(l.to_string());
                continue;
            };
            let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
            if digits == 0 || !rest[digits..].starts_with(':') {
                out.push(l.to_string());
                continue;
            }
            let line = self.line(rest[..digits].parse().ok()?)?;
            let tail = &rest[digits..];
            // `:COL: ` and the message.
            let (col, message) = match tail[1..].find(": ") {
                Some(i) => tail.split_at(i + 3),
                None => (tail, ""),
            };
            out.push(format!("{path}:{line}{col}{}", self.words(message)?));
        }
        Some(out.join("\n"))
    }

    /// A step moved.
    pub fn step(&self, t: &StepTrace) -> Option<StepTrace> {
        let mut t = t.clone();
        t.line = self.line(t.line)?;
        t.against_line = self.line(t.against_line)?;
        for l in &mut t.across {
            *l = self.line(*l)?;
        }
        t.message = self.words(&t.message)?;
        if let Some(r) = &t.recovery {
            t.recovery = Some(self.words(r)?);
        }
        if let Some(d) = &mut t.diagnostic {
            d.at.line = self.line(d.at.line)?;
            d.message = self.words(&d.message)?;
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
    pub fn warning(&self, path: &str, w: &Warning) -> Option<Warning> {
        Some(Warning {
            line: self.line(w.line)?,
            column: w.column,
            message: self.words(&w.message)?,
            rendered: self.rendered(path, &w.rendered)?,
        })
    }

    /// A syntax error moved.
    pub fn syntax(&self, path: &str, e: &SyntaxError) -> Option<SyntaxError> {
        Some(SyntaxError {
            line: self.line(e.line)?,
            column: e.column,
            message: self.words(&e.message)?,
            rendered: self.rendered(path, &e.rendered)?,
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

    fn map() -> LineMap {
        LineMap::new(&[3, 5, 9, 12], &[4, 6, 11, 14])
    }

    #[test]
    fn the_checkers_words_are_mapped_and_quotes_left_alone() {
        let m = map();
        assert_eq!(
            m.words("`a` is used by the assumption of line 12, which is in force")
                .as_deref(),
            Some("`a` is used by the assumption of line 14, which is in force")
        );
        assert_eq!(
            m.words("under the substitutions of lines 3, 5 and 9 this")
                .as_deref(),
            Some("under the substitutions of lines 4, 6 and 11 this")
        );
        assert_eq!(
            m.words("in `M` (line 5, column 17)").as_deref(),
            Some("in `M` (line 6, column 17)")
        );
        // Quoted source, other words and numbers that are not lines stay.
        assert_eq!(
            m.words("`line 3` has 12 terms; this line has more; inline 3")
                .as_deref(),
            Some("`line 3` has 12 terms; this line has more; inline 3")
        );
        // A line the map does not know: the move fails.
        assert_eq!(m.words("the assumption of line 4"), None);
    }

    #[test]
    fn a_rendered_diagnostic_moves_its_head_and_keeps_its_source() {
        let m = map();
        let r = "t.proof:5:7: this depends on line 3\n  claim line 3 = x\n        ^";
        assert_eq!(
            m.rendered("t.proof", r).as_deref(),
            Some("t.proof:6:7: this depends on line 4\n  claim line 3 = x\n        ^")
        );
        assert_eq!(m.rendered("t.proof", "t.proof:7:1: x"), None);
        assert!(LineMap::new(&[1, 2], &[1, 2]).is_identity());
        assert!(!m.is_identity());
    }
}
