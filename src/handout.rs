//! Worked-example handouts and exercise sheets: checked proof files (and literate documents,
//! with their prose) turned into a document for students or their instructor, in HTML (with
//! native MathML), Markdown (with `$…$` math) or LaTeX (a standalone document for `pdflatex`).
//!
//! A [`Handout`] holds the traces of the files in order, the prose of the literate ones, the
//! errata the checker found and the figures; [`crate::doc::layout`] turns it into the document
//! tree and the writers in [`crate::render`] only mark the tree up.
//!
//! ```
//! use quatlab::check::check_source;
//! use quatlab::handout::{render, Edition, Format, Handout, Options};
//!
//! let f = check_source("q.proof", "title: Conjugates\nquaternion p, q\nclaim (p q)* = q* p*\n");
//! let h = Handout::new(vec![f.clone()], &Options::default());
//! let html = render(&h, Format::Html);
//! assert!(html.contains("<math") && html.contains("Let "));
//! let opts = Options { edition: Edition::Instructor, ..Options::default() };
//! assert!(render(&Handout::new(vec![f], &opts), Format::Html).contains("<details"));
//! ```

pub use crate::doc::layout::verdict_label;
pub use crate::doc::{Edition, ErratumEntry, Format, Handout, Options};

use crate::check::FileTrace;
use crate::exercises::Sheet;
use crate::literate::Document;
use std::path::PathBuf;

/// Renders a handout in its edition.
pub fn render(h: &Handout, format: Format) -> String {
    let d = crate::doc::layout::handout(h, h.edition);
    write(&d, format)
}

/// Renders a handout as Markdown with each figure in an SVG file of its own, named
/// `PREFIX-ID.svg`: returns the Markdown and the files (name and contents) to write beside it.
pub fn render_md_with_files(h: &Handout, prefix: &str) -> (String, Vec<(String, String)>) {
    let d = crate::doc::layout::handout(h, h.edition);
    crate::render::md::write_with_files(&d, prefix)
}

/// Renders an exercise sheet.
pub fn render_sheet(s: &Sheet, format: Format) -> String {
    write(&crate::doc::sheet::sheet(s), format)
}

fn write(d: &crate::doc::Document, format: Format) -> String {
    match format {
        Format::Html => crate::render::html::write(d),
        Format::Md => crate::render::md::write(d),
        Format::Tex => crate::render::tex::write(d),
    }
}

/// Checks files and directories as `quatlab check` does and, for each literate document
/// among them, parses its prose for the handout; a plain proof file's full-line comments are
/// its prose ([`Document::of_proof`]).
pub fn check_documents(paths: &[PathBuf]) -> (Vec<FileTrace>, Vec<Option<Document>>) {
    let files = crate::driver::check_paths(paths);
    let documents = files
        .iter()
        .map(|f| {
            let path = std::path::Path::new(&f.path);
            if f.unreadable.is_some() {
                return None;
            }
            let src = std::fs::read_to_string(path).ok()?;
            let src = src.strip_prefix('\u{feff}').unwrap_or(&src);
            if crate::literate::is_markdown_path(path) {
                return Some(Document::parse(src));
            }
            // A plain proof file's comments are its prose.
            let d = Document::of_proof(src);
            d.blocks
                .iter()
                .any(|b| !matches!(b, crate::doc::Block::ProofSlot(_)))
                .then_some(d)
        })
        .collect();
    (files, documents)
}
