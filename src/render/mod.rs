//! Renderers: a [`FileTrace`](crate::check::FileTrace) to text (the snapshot format) and JSON.

mod json;
mod text;

pub use json::json_report;
pub use text::{text_file, text_report};
