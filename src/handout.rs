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
pub use crate::doc::{Edition, ErratumEntry, Format, Handout, Options, Placed};

use crate::check::FileTrace;
use crate::exercises::Sheet;
use crate::literate::Document;
use std::path::PathBuf;

/// Renders a handout in its edition.
pub fn render(h: &Handout, format: Format) -> String {
    let d = crate::doc::layout::handout(h, h.edition);
    write(&d, format)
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
/// among them, parses its prose for the handout.
pub fn check_documents(paths: &[PathBuf]) -> (Vec<FileTrace>, Vec<Option<Document>>) {
    let files = crate::check::check_paths(paths);
    let documents = files
        .iter()
        .map(|f| {
            let path = std::path::Path::new(&f.path);
            if f.unreadable.is_some() || !crate::literate::is_markdown_path(path) {
                return None;
            }
            let src = std::fs::read_to_string(path).ok()?;
            Some(Document::parse(
                src.strip_prefix('\u{feff}').unwrap_or(&src),
            ))
        })
        .collect();
    (files, documents)
}
