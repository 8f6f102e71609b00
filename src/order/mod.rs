//! Order: certificates of non-negativity on the assumption set.
//!
//! [`sos::certify`] proves `f ≥ 0` (or `f > 0`) from known non-negative values modulo the
//! relations of a context, with a certificate whose identity the exact engine checks;
//! [`sdp`] is the floating-point search that proposes candidates, [`linalg`] the exact
//! elimination and `L D Lᵀ` that decide them.
pub(crate) mod linalg;
pub(crate) mod sdp;
pub(crate) mod sos;

use crate::exact::ctx::Ctx;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::Point;
use crate::exact::poly::Poly;
use sos::{certify, Hyp, Search};
use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

/// The largest half degree of the monomial bases tried when an order assumption decides a
/// branch of the evaluator (`slerp_shortest`, the robust extraction).
pub const BRANCH_DEGREE: u32 = 2;

/// `num · den` of an exact scalar: a polynomial with the sign of the value wherever it is
/// defined; `None` for an error value or one whose sign depends on an unknown sign `σ`.
pub fn sign_poly(ctx: &Ctx, x: &Ex) -> Option<Poly> {
    if x.err().is_some() {
        return None;
    }
    let p = ctx.mul(x.num()?, x.den()?).ok()?;
    ctx.signs_in(&p).is_empty().then_some(p)
}

/// The order assumptions in force in one statement's context, as known non-negative values,
/// with the outcomes of the searches made so far: a statement evaluates its sides several
/// times (the decision, its sample points, the hints), and each search is made once.
///
/// The points of the assumption set are drawn when a search first asks for them, by the
/// function the facts were made with (which keeps what they are drawn from): most statements
/// make no search, and drawing them costs more than deciding most steps. Whether there is a
/// point at all asks only for the first. The default facts have no hypotheses and no points.
#[derive(Default)]
pub struct Facts {
    /// The known non-negative values.
    pub hyps: Vec<Hyp>,
    /// The first point, once drawn, and whether more may follow it.
    first: OnceCell<Option<(Point, bool)>>,
    /// Points of the assumption set, once drawn: a value negative at one of them has no
    /// certificate, and no search is made for it.
    points: OnceCell<Vec<Point>>,
    /// How many points are drawn at most.
    most: usize,
    /// Draws the `k`-th point: the point, and whether the `k + 1`-th may be looked for.
    draw: Option<PointDraw>,
    cache: RefCell<HashMap<(Poly, bool, u32), bool>>,
}

/// The function that draws the `k`-th point of an assumption set: the point, and whether the
/// next may be looked for; `None` when there is none.
pub type PointDraw = Box<dyn Fn(usize) -> Option<(Point, bool)>>;

impl std::fmt::Debug for Facts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Facts")
            .field("hyps", &self.hyps)
            .field("points", &self.points.get())
            .finish_non_exhaustive()
    }
}

impl Facts {
    /// The facts `hyps` whose points, at most `most` of them, `draw` gives when they are first
    /// asked for, with an empty cache.
    pub fn drawn_by(hyps: Vec<Hyp>, most: usize, draw: PointDraw) -> Rc<Facts> {
        Rc::new(Facts {
            hyps,
            first: OnceCell::new(),
            points: OnceCell::new(),
            most,
            draw: Some(draw),
            cache: RefCell::new(HashMap::new()),
        })
    }

    fn first(&self) -> Option<&(Point, bool)> {
        self.first
            .get_or_init(|| match (&self.draw, self.most) {
                (Some(d), 1..) => d(0),
                _ => None,
            })
            .as_ref()
    }

    /// Whether the assumption set has a known point (drawing only the first).
    pub fn has_point(&self) -> bool {
        self.first().is_some()
    }

    /// The points of the assumption set (drawn now if they were not yet).
    pub fn points(&self) -> &[Point] {
        self.points.get_or_init(|| {
            let Some((p, mut more)) = self.first().cloned() else {
                return Vec::new();
            };
            let mut out = vec![p];
            while more && out.len() < self.most {
                match self.draw.as_ref().and_then(|d| d(out.len())) {
                    Some((p, m)) => {
                        out.push(p);
                        more = m;
                    }
                    None => break,
                }
            }
            out
        })
    }

    /// Whether `p` is negative (or zero, when `strict`) at one of the points.
    fn fails_at_a_point(&self, ctx: &Rc<Ctx>, p: &Poly, strict: bool) -> bool {
        self.points().iter().any(|pt| {
            let v = with_ctx(ctx, || pt.eval(&Ex::poly(ctx, p.clone())));
            // A value the point does not determine (a generator adjoined after it) tells
            // nothing.
            match v.sign() {
                Ok(s) if v.is_numeric() => s < 0 || (strict && s == 0),
                _ => false,
            }
        })
    }

    /// Whether the facts prove `p ≥ 0` (`p > 0` when `strict`) by an exact certificate with
    /// bases up to half degree `max_degree`.
    pub fn proves_poly(&self, ctx: &Rc<Ctx>, p: &Poly, strict: bool, max_degree: u32) -> bool {
        if self.hyps.is_empty() && p.as_constant().is_none() {
            return false;
        }
        let key = (p.clone(), strict, max_degree);
        if let Some(r) = self.cache.borrow().get(&key) {
            return *r;
        }
        if self.fails_at_a_point(ctx, p, strict) {
            self.cache.borrow_mut().insert(key, false);
            return false;
        }
        let r = matches!(
            with_ctx(ctx, || certify(ctx, p, &self.hyps, strict, max_degree)),
            Ok(Search::Proved(_))
        );
        self.cache.borrow_mut().insert(key, r);
        r
    }

    /// Whether the facts prove `x ≥ 0` (`x > 0` when `strict`) for an exact scalar.
    pub fn proves(&self, ctx: &Rc<Ctx>, x: &Ex, strict: bool, max_degree: u32) -> bool {
        sign_poly(ctx, x).is_some_and(|p| self.proves_poly(ctx, &p, strict, max_degree))
    }
}
