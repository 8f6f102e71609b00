//! A document as the server holds it: its text, its kind, the proof text the checker reads
//! (for a literate document, the `.md` with everything outside the `quatlab` blocks blanked,
//! byte for byte) and its parse; and the conversion of positions between the checker's
//! byte offsets and characters and the protocol's lines and code units.

use crate::check::Warning;
use crate::driver::FileKind;
use crate::lang::{Diagnostic, SourceDiagnostic, SourceMap};
use crate::literate;
use lsp_types::{Position, Range};

/// How the protocol counts the characters of a line: UTF-16 code units (the protocol's
/// default) or bytes of UTF-8, when the client offers it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Bytes of UTF-8.
    Utf8,
    /// UTF-16 code units.
    Utf16,
}

impl Encoding {
    /// The length of `c` in this encoding.
    fn len(self, c: char) -> usize {
        match self {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        }
    }
}

/// A document, ready for checking.
#[derive(Clone, Debug)]
pub struct Doc {
    /// The path shown in the checker's messages.
    pub path: String,
    /// The text as the editor has it.
    pub text: String,
    /// A proof file or a literate document.
    pub kind: FileKind,
    /// The bytes of a byte-order mark at the start of `text` (the checker never sees it).
    pub base: usize,
    /// The proof text: `text` after its byte-order mark, for a literate document with its
    /// prose blanked; its offsets plus `base` are `text`'s.
    pub proof: String,
    /// The Markdown headings that start sections, as the checker takes them.
    pub headings: Vec<(usize, String)>,
    /// Whether there is a proof to check (a literate document needs a `quatlab` block).
    pub has_proof: bool,
    /// The warnings of the prose math a literate document's reader could not read.
    pub prose_warnings: Vec<Warning>,
    /// The statements of the proof text.
    pub file: crate::lang::File,
    /// Where each line of the proof text starts.
    line_starts: Vec<usize>,
}

impl Doc {
    /// Reads `text`, the document shown as `path`, of the given kind.
    pub fn new(path: &str, text: &str, kind: FileKind) -> Doc {
        let body = text.strip_prefix('\u{feff}').unwrap_or(text);
        let base = text.len() - body.len();
        let (proof, headings, has_proof, prose_warnings) = match kind {
            FileKind::Proof => (body.to_string(), Vec::new(), true, Vec::new()),
            FileKind::Literate => {
                let doc = literate::parse(body);
                let map = SourceMap::new(body);
                // As the driver turns them into warnings (`driver::check_literate`).
                let warnings = doc
                    .errors
                    .iter()
                    .map(|d| {
                        let lc = map.line_col(d.span.start);
                        let shown = Diagnostic::new(
                            d.span,
                            format!("this math is shown as written: {}", d.message),
                        );
                        Warning {
                            line: lc.line,
                            column: lc.col,
                            message: shown.message.clone().into(),
                            rendered: SourceDiagnostic::new(path, body, &shown),
                        }
                    })
                    .collect();
                (doc.proof, doc.sections, doc.proof_blocks > 0, warnings)
            }
        };
        let (file, _) = crate::lang::parse(&proof);
        let line_starts = std::iter::once(0)
            .chain(proof.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Doc {
            path: path.to_string(),
            text: text.to_string(),
            kind,
            base,
            proof,
            headings,
            has_proof,
            prose_warnings,
            file,
            line_starts,
        }
    }

    /// The number of lines of the proof text.
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// The byte range of the 1-based `line` of the proof text, without its line terminator.
    pub fn line_span(&self, line: usize) -> (usize, usize) {
        let Some(&start) = line.checked_sub(1).and_then(|i| self.line_starts.get(i)) else {
            return (self.proof.len(), self.proof.len());
        };
        let mut end = self
            .line_starts
            .get(line)
            .map_or(self.proof.len(), |n| n.saturating_sub(1));
        if end > start && self.proof.as_bytes().get(end - 1) == Some(&b'\r') {
            end -= 1;
        }
        (start, end.max(start))
    }

    /// The text of the 1-based `line` of the proof text.
    pub fn line_text(&self, line: usize) -> &str {
        let (s, e) = self.line_span(line);
        self.proof.get(s..e).unwrap_or("")
    }

    /// The 1-based line of a byte offset of the proof text.
    pub fn line_of(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&s| s <= offset).max(1)
    }

    /// The byte offset of the 1-based character column `col` of `line` (the checker's
    /// columns), clamped to the line.
    pub fn offset_of_col(&self, line: usize, col: usize) -> usize {
        let (s, e) = self.line_span(line);
        let text = self.proof.get(s..e).unwrap_or("");
        s + text
            .char_indices()
            .nth(col.saturating_sub(1))
            .map_or(text.len(), |(i, _)| i)
    }

    /// The byte offset `n` characters after `offset`, within its line.
    pub fn advance_chars(&self, offset: usize, n: usize) -> usize {
        let (_, e) = self.line_span(self.line_of(offset));
        let rest = self.proof.get(offset..e.max(offset)).unwrap_or("");
        offset + rest.char_indices().nth(n).map_or(rest.len(), |(i, _)| i)
    }

    /// The protocol position of a byte offset of the proof text.
    pub fn position(&self, offset: usize, enc: Encoding) -> Position {
        let offset = offset.min(self.proof.len());
        let line = self.line_of(offset);
        let (s, _) = self.line_span(line);
        let before = self.proof.get(s..offset.max(s)).unwrap_or("");
        let mut character: usize = before.chars().map(|c| enc.len(c)).sum();
        // The byte-order mark is one character of the editor's first line.
        if line == 1 && self.base > 0 {
            character += enc.len('\u{feff}');
        }
        Position::new((line - 1) as u32, character as u32)
    }

    /// The protocol range of a byte range of the proof text.
    pub fn range(&self, start: usize, end: usize, enc: Encoding) -> Range {
        Range::new(
            self.position(start, enc),
            self.position(end.max(start), enc),
        )
    }

    /// The range of the 1-based `line`'s text, without its leading and trailing blanks.
    pub fn line_range(&self, line: usize, enc: Encoding) -> Range {
        let (s, e) = self.line_span(line);
        let text = self.proof.get(s..e).unwrap_or("");
        let lead = text.len() - text.trim_start().len();
        let trail = text.len() - text.trim_end().len();
        let (a, b) = (s + lead, e - trail);
        self.range(a, b.max(a), enc)
    }

    /// The byte offset of the proof text at a protocol position (clamped to its line).
    pub fn offset(&self, pos: Position, enc: Encoding) -> usize {
        let line = pos.line as usize + 1;
        if line > self.line_count() {
            return self.proof.len();
        }
        let (s, e) = self.line_span(line);
        let text = self.proof.get(s..e).unwrap_or("");
        let mut units = pos.character as usize;
        if line == 1 && self.base > 0 {
            units = units.saturating_sub(enc.len('\u{feff}'));
        }
        let mut seen = 0;
        for (i, c) in text.char_indices() {
            if seen >= units {
                return s + i;
            }
            seen += enc.len(c);
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units_and_utf8_bytes() {
        // `θ` and `²` are one UTF-16 unit and two UTF-8 bytes each; `𝑥` is two units, four bytes.
        let d = Doc::new("t.proof", "angle θ\nclaim cos²θ = 𝑥 θ\n", FileKind::Proof);
        let off = d.proof.find(" = ").unwrap();
        assert_eq!(d.position(off, Encoding::Utf16), Position::new(1, 11));
        assert_eq!(d.position(off, Encoding::Utf8), Position::new(1, 13));
        let after = d.proof.rfind(" θ\n").unwrap();
        assert_eq!(d.position(after, Encoding::Utf16), Position::new(1, 16));
        assert_eq!(d.position(after, Encoding::Utf8), Position::new(1, 20));
        for enc in [Encoding::Utf8, Encoding::Utf16] {
            assert_eq!(d.offset(d.position(off, enc), enc), off);
            assert_eq!(d.offset(d.position(after, enc), enc), after);
        }
        // The checker's character columns.
        assert_eq!(d.offset_of_col(2, 12), off);
        assert_eq!(d.advance_chars(off, 3), off + 3);
    }

    #[test]
    fn a_byte_order_mark_is_one_character_of_the_first_line() {
        let d = Doc::new("t.proof", "\u{feff}scalar a\n", FileKind::Proof);
        assert_eq!(d.position(0, Encoding::Utf16), Position::new(0, 1));
        assert_eq!(d.offset(Position::new(0, 1), Encoding::Utf16), 0);
    }
}
