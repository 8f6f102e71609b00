//! The document model of handouts and exercise sheets: one tree of [`Block`]s and
//! [`Inline`]s that the writers in [`crate::render`] (`html`, `md`, `tex`) only escape and mark
//! up.
//!
//! [`layout`] turns checked files (their traces, and for a literate document its prose) into a
//! tree, stating the context of every step in words (declarations, `let`s, assumptions with
//! their scope, `with` substitutions, side conditions); `sheet` does the same for an exercise
//! sheet. Formulas in the tree are [`Node`]s of [`formula`], the one typesetting of
//! expressions, so every back end writes the same mathematics.
//!
//! ```
//! use quatlab::check::check_source;
//! use quatlab::doc::{layout, Block, Edition, Handout, Options};
//!
//! let f = check_source("u.proof", "quaternion q\nassume |q| = 1\nclaim |q|² = 1\n");
//! let h = Handout::new(vec![f], &Options::default());
//! let d = layout::handout(&h, Edition::Student);
//! assert!(d.blocks.iter().any(|b| matches!(b, Block::Group { .. })));
//! ```

pub mod formula;
pub mod layout;
pub(crate) mod sheet;

pub use layout::{ErratumEntry, Handout, Options};

use formula::Node;

/// The output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// One self-contained HTML file with MathML and inline SVG.
    Html,
    /// Markdown with `$…$` and `$$…$$` math.
    Md,
    /// A standalone LaTeX document.
    Tex,
}

impl Format {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Html => "html",
            Format::Md => "md",
            Format::Tex => "tex",
        }
    }
}

/// Who a handout is for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Edition {
    /// The derivation, its justifications, small verdict marks and the errata explained.
    #[default]
    Student,
    /// The student edition with, for every step, its source line, both sides in `f64`, and
    /// the exact witness and residual of a refuted step.
    Instructor,
}

impl Edition {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Edition::Student => "student",
            Edition::Instructor => "instructor",
        }
    }
}

/// How a piece of text is coloured: by the verdict it reports, or muted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    /// A step that holds.
    Ok,
    /// A step that fails.
    Bad,
    /// An erratum, refuted as its file says.
    Erratum,
    /// A common mistake shown to students, refuted as its file says.
    Mistake,
    /// Secondary text (sources, file names, checks).
    Muted,
}

impl Tone {
    /// A short class name (`ok`, `bad`, `erratum`, `mistake`, `muted`).
    pub fn class(self) -> &'static str {
        match self {
            Tone::Ok => "ok",
            Tone::Bad => "bad",
            Tone::Erratum => "erratum",
            Tone::Mistake => "mistake",
            Tone::Muted => "muted",
        }
    }
}

/// Inline content.
#[derive(Clone, Debug, PartialEq)]
pub enum Inline {
    /// Words.
    Text(String),
    /// An inline formula.
    Math(Node),
    /// A number printed as the computer prints it (an `f64`), never broken across lines.
    Num(String),
    /// Code.
    Code(String),
    /// Emphasis.
    Emph(Vec<Inline>),
    /// Strong emphasis.
    Strong(Vec<Inline>),
    /// A link; a url that starts with `#` points into the document.
    Link {
        /// Where it points.
        url: String,
        /// Its text.
        content: Vec<Inline>,
    },
    /// An image.
    Image {
        /// Its address.
        url: String,
        /// Its alternative text.
        alt: String,
    },
    /// A small verdict mark (`✓`), with its words for readers and screen readers.
    Mark {
        /// Its colour.
        tone: Tone,
        /// The mark.
        mark: String,
        /// What it means (`verified`).
        words: String,
    },
    /// A line break.
    Break,
    /// Raw HTML from a literate document (only the HTML writer keeps it).
    Html(String),
}

/// The alignment of a table column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// No alignment given.
    None,
    /// `:---`.
    Left,
    /// `:---:`.
    Center,
    /// `---:`.
    Right,
}

/// How a list is numbered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ListStyle {
    /// Bullets.
    Bullet,
    /// 1, 2, 3, … from the given number.
    Numbered(u64),
    /// (a), (b), (c), …
    Letters,
}

/// What a group of blocks is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroupKind {
    /// The errata listed at the front.
    Errata,
    /// One checked file.
    Article,
    /// A claim and its chain of steps.
    Claim,
    /// The value of a `show`.
    Show,
    /// The statements that set the scene (declarations, assumptions, `let`s).
    Context,
    /// A common mistake shown to students (a step marked `mistake` and refuted), set apart
    /// in its place with its explanation and the correction.
    Mistake,
    /// The answer key of a sheet, on a new page.
    Key,
}

/// A block of the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 1 (the title) to 6.
    Heading {
        /// Its level.
        level: u8,
        /// Its content.
        content: Vec<Inline>,
    },
    /// A paragraph.
    Para(Vec<Inline>),
    /// A paragraph of secondary text.
    Note(Vec<Inline>),
    /// A displayed formula.
    Display(Node),
    /// A list of items, each a sequence of blocks.
    List {
        /// Its numbering.
        style: ListStyle,
        /// The items.
        items: Vec<Vec<Block>>,
    },
    /// A block quote.
    Quote(Vec<Block>),
    /// A table.
    Table {
        /// Each column's alignment.
        align: Vec<Align>,
        /// The header cells.
        head: Vec<Vec<Inline>>,
        /// The rows.
        rows: Vec<Vec<Vec<Inline>>>,
    },
    /// Preformatted text; `error` marks a diagnostic.
    Code {
        /// The text.
        text: String,
        /// Whether it reports an error.
        error: bool,
    },
    /// Raw HTML from a literate document (only the HTML writer keeps it).
    Html(String),
    /// A thematic break.
    Rule,
    /// A checked step.
    Step(StepRow),
    /// Blocks that belong together.
    Group {
        /// What they are.
        kind: GroupKind,
        /// An anchor, if links point here.
        id: Option<String>,
        /// The blocks.
        blocks: Vec<Block>,
    },
    /// A figure of a file, as data: the writers draw it.
    Figure {
        /// Its anchor, unique in the document.
        id: String,
        /// What it plots.
        figure: crate::figure::Figure,
    },
    /// Instructor detail: labelled values, collapsed in HTML.
    Detail(Detail),
    /// Where the `n`-th `quatlab` block of a literate document's prose stands (its index in
    /// [`crate::literate::Document::proof_blocks`]): the layout puts the block's checked
    /// steps in its place, so a laid-out document holds none, and the writers write nothing
    /// for one.
    ProofSlot(usize),
}

/// A checked step of a chain: one row of an aligned display, `lhs REL rhs`, its reason to the
/// right and its mark at the margin. Consecutive steps in a list of blocks are one display,
/// aligned at the relation; the first row of a display carries the left side.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRow {
    /// Its anchor.
    pub id: String,
    /// Its source line, shown in the instructor edition.
    pub line: Option<usize>,
    /// Its colour.
    pub tone: Tone,
    /// The left side, on the first row of a display (later rows continue the line before).
    pub lhs: Option<Node>,
    /// The relation and right side (`= rhs`); `None` for a statement that failed to
    /// evaluate, whose source is in `code`.
    pub formula: Option<Node>,
    /// The statement's source, for a step that is not a relation.
    pub code: Option<String>,
    /// The verdict mark, at the margin.
    pub verdict: Vec<Inline>,
    /// The justification (`by …`), to the right of the row; empty without one.
    pub reason: Vec<Inline>,
    /// Notes under the step: erratum, why it fails, side conditions, hints.
    pub notes: Vec<Vec<Inline>>,
    /// The rendered diagnostic of an error, with its caret line.
    pub diagnostic: Option<String>,
    /// Instructor detail.
    pub detail: Option<Detail>,
}

/// Labelled values: the `f64` evaluation, the witness and the residual of a step.
#[derive(Clone, Debug, PartialEq)]
pub struct Detail {
    /// The summary line (what the detail is about).
    pub summary: String,
    /// Each row: a label and its value.
    pub rows: Vec<(String, Vec<Inline>)>,
}

/// A whole document.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// The title as plain text (for `<title>` and PDF metadata).
    pub title: String,
    /// The title as typeset content.
    pub heading: Vec<Inline>,
    /// The line under the title.
    pub subtitle: Vec<Inline>,
    /// The body.
    pub blocks: Vec<Block>,
}
