//! quatlab: exact verification of 3D rotation mathematics.
//!
//! A lecturer writes a derivation step by step in a plain-text `*.proof` file, or in a
//! literate Markdown document whose `quatlab` blocks hold the proof. quatlab decides every
//! step **exactly** (rationals, square roots, sines and cosines of symbolic angles, unit
//! constraints), evaluates it in `f64` beside the verdict, explains a failure with an exact
//! witness point, and turns the file into a handout.
//!
//! # The pipeline
//!
//! ```text
//! text ─lang::parse─▶ syntax tree + diagnostics ─lang::eval─▶ values ─check─▶ FileTrace ─render─▶ text | json | html | md | tex
//! ```
//!
//! - [`lang`] parses (never failing: every syntax error is a diagnostic with its span) and
//!   evaluates expressions over a [`lang::eval::Domain`];
//! - [`geom`] is the geometry (quaternions with the Hamilton product, vectors, matrices,
//!   extractions, interpolation), written once over the [`scalar::Scalar`] trait;
//! - [`exact`] is the exact scalar [`Ex`]: fractions of polynomials in normal form modulo the
//!   relations of the radicals, angle bases and unit constraints in a context;
//! - [`check`] decides each step and builds the [`FileTrace`] every renderer reads;
//! - [`driver`] finds the files, reads each by its kind (a proof file, or a literate
//!   document through [`literate`]) and hands the proof text to [`check`];
//! - [`render`], [`handout`] and [`exercises`] turn traces into reports, handouts and sheets;
//!   [`lsp`] serves the same checks to an editor (`quatlab lsp`).
//!
//! # Checking a proof
//!
//! ```
//! use quatlab::{check_source, Verdict};
//!
//! let trace = check_source(
//!     "conj.proof",
//!     "quaternion p, q\n\
//!      claim (p q)* = q* p*\n\
//!      claim p q = q p\n",
//! );
//! let verdicts: Vec<Verdict> = trace.steps().map(|s| s.verdict).collect();
//! assert_eq!(verdicts, [Verdict::Verified, Verdict::Refuted]);
//! // A refutation comes with an exact point where the two sides differ.
//! let refuted = trace.steps().nth(1).and_then(|s| s.witness.as_ref());
//! assert!(refuted.is_some_and(|w| !w.point.is_empty()));
//! // The exit status of `quatlab check` for these files: 1, a step failed.
//! assert_eq!(quatlab::exit_code(&[trace]), 1);
//! ```
//!
//! # Exact quaternions
//!
//! [`Quat`] is generic over the scalar; with [`Ex`] its arithmetic is exact, square roots
//! included. Constants built outside an explicit context go into the thread's default
//! context; [`exact::ex::with_fresh_ctx`] keeps a computation's radicals to itself.
//!
//! ```
//! use quatlab::exact::ex::with_fresh_ctx;
//! use quatlab::scalar::Scalar;
//! use quatlab::{Ex, Quat, Vec3};
//!
//! with_fresh_ctx(|| {
//!     // A quarter turn about z: q = (0, 0, sin 45°, cos 45°) with sin 45° = cos 45° = √2/2.
//!     let h = Ex::from_int(2).sqrt().div(Ex::from_int(2));
//!     let q = Quat::new(Ex::zero(), Ex::zero(), h.clone(), h);
//!     assert_eq!(q.norm2().as_rational(), Some(quatlab::exact::coeff::Q::int(1)));
//!     // q p q* turns x into y, exactly.
//!     let x = Vec3::new(Ex::one(), Ex::zero(), Ex::zero());
//!     let y = q.rotate_vector(&x);
//!     let exact: Vec<_> = [y.x, y.y, y.z].iter().map(|c| c.as_rational()).collect();
//!     let int = |n| Some(quatlab::exact::coeff::Q::int(n));
//!     assert_eq!(exact, [int(0), int(1), int(0)]);
//! });
//! ```
//!
//! The rest of this page is the language reference, `docs/reference.md`, which
//! `quatlab reference` prints.
//!
#![doc = include_str!("../docs/reference.md")]
#![warn(missing_docs)]
pub mod audit;
pub mod budget;
pub mod check;
pub mod cli;
pub mod doc;
pub mod driver;
pub mod emit;
pub mod exact;
pub mod exercises;
pub mod figure;
pub mod geom;
pub mod handout;
pub mod lang;
pub mod laws;
pub mod literate;
pub mod lsp;
pub(crate) mod num;
pub(crate) mod order;
pub mod render;
pub mod scalar;
pub mod watch;

pub use check::{check_source, exit_code, FileTrace, Item, StepTrace, Summary, Verdict};
pub use driver::{check_path, check_paths};
pub use exact::ex::Ex;
pub use geom::{Mat, Quat, Vec3};
pub use lang::{parse, Diagnostic};
pub use scalar::Scalar;
