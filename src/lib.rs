//! quatlab: exact verification of 3D rotation mathematics.
//!
//! The crate checks proof files and literate proof documents ([`check`]), built on an exact
//! scalar ([`exact`]), generic geometry ([`geom`]), the proof language ([`lang`]) and the
//! renderers of reports and handouts ([`render`]). The rest of this page is the language
//! reference, `docs/reference.md`, which `quatlab reference` prints.
//!
#![doc = include_str!("../docs/reference.md")]
pub mod budget;
pub mod check;
pub mod exact;
pub mod exercises;
pub mod geom;
pub mod handout;
pub mod lang;
pub mod literate;
pub mod order;
pub mod render;
pub mod scalar;
