//! Renderers: a [`FileTrace`](crate::check::FileTrace) to text (the snapshot format) and JSON.

mod json;
mod text;

pub use json::json_report;
pub use text::{text_file, text_report};
pub mod figures;
pub(crate) mod font;
pub mod html;
pub mod math;
pub mod md;
pub mod tex;
