//! The proof language: lexer, parser, syntax tree, diagnostics, printing and evaluation.
//!
//! [`parse`] never fails: it returns the statements that parsed and every diagnostic (with
//! byte spans), and [`render_diagnostic`] prints one as `file:line:col: message` with the
//! source line and carets. [`to_source`] prints an expression back in the file's notation.
//! [`eval`] evaluates expressions over any [`eval::Domain`]; [`domain`] has the exact and the
//! `f64` domains, so both run the same code.
//!
//! ```
//! use quatlab::lang::{parse, to_source, StmtKind};
//!
//! let (file, diags) = parse("quaternion p, q\nclaim (p q)* = q* p*\n");
//! assert!(diags.is_empty());
//! let StmtKind::Claim(claim) = &file.stmts[1].kind else { panic!() };
//! assert_eq!(to_source(&claim.first), "(p q)*");
//! ```

mod angles;
pub mod ast;
pub(crate) mod diag;
pub mod domain;
mod env;
pub mod eval;
pub mod letters;
pub(crate) mod lexer;
mod parser;
mod print;
pub(crate) mod spec;
pub(crate) mod suggest;
pub(crate) mod user_fn;
mod value;

#[cfg(test)]
mod tests;

pub use ast::{
    Assume, BinOp, ChainItem, Claim, Decl, DeclKind, Expr, ExprKind, FigureArg, FigureKind,
    FigureRange, FigureStmt, File, Formula, Func, Ident, Let, Meta, MetaKey, NormStyle, Note,
    QuatUnit, Rel, RelKind, Step, Stmt, StmtKind, Subst, With,
};
pub use diag::{
    render_diagnostic, Diagnostic, LineCol, Message, Part, SourceDiagnostic, SourceMap, Span,
};
pub(crate) use env::overlaps;
pub use lexer::{lex, Keyword, Token, TokenKind};
pub(crate) use parser::suggest_split;
pub use parser::{parse, parse_expr, parse_formula, MAX_DEPTH, MAX_LINE_TOKENS};
pub(crate) use print::number_text;
pub use print::to_source;
pub(crate) use print::{precedence, Prec};
pub use spec::{ArgKind, Arity, BuiltinSpec, Notation, Roots};
