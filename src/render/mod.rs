//! Renderers: a [`FileTrace`](crate::check::FileTrace) to text (the snapshot format) and JSON.

pub(crate) mod json;
mod text;

pub use json::{json_report, Report};
pub use text::{
    float_disagrees, is_failure, shows_float, summary_line_of, text_file, text_file_with,
    text_report, text_report_with, View, F64_RELATIVE_BOUND,
};
pub mod figures;
pub(crate) mod font;
pub(crate) mod html;
pub mod math;
pub(crate) mod md;
pub(crate) mod tex;
