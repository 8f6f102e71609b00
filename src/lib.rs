//! quatlab: exact verification of 3D rotation mathematics.
pub mod budget;
pub mod check;
pub mod exact;
pub mod exercises;
pub mod geom;
pub mod handout;
pub mod lang;
pub mod literate;
pub mod render;
pub mod scalar;
