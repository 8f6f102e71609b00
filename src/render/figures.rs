//! The handout's figures, drawn with `plotters`: once to SVG (for HTML and Markdown) and once
//! to TikZ (for LaTeX), from the same drawing code.
//!
//! Two figures exist:
//!
//! - [`extraction_error`]: the `f64` error of the lecture's extraction, of the robust
//!   extraction and of nalgebra's `UnitQuaternion::from_rotation_matrix` against the exact
//!   quaternion, as the rotation angle approaches 180°. The rotations are rational (a rational
//!   axis and a half angle from a rational point on the unit circle), so the exact matrix and
//!   the exact quaternion are known; each method sees the correctly rounded matrix, and its
//!   error is computed exactly (the `f64` result converted to a rational).
//! - [`interpolation_paths`]: the path of a point under the lecture's two keyframes
//!   interpolated by Euler-angle lerp and by slerp.

use crate::exact::coeff::Q;
use crate::exact::ex::Ex;
use crate::exact::rational_to_f64;
use crate::geom::{
    matrix, quat_from_matrix, quat_from_matrix_robust, rot_x, rot_y, slerp_f64, Mat, Quat, Vec3,
};
use nalgebra::{Rotation3, UnitQuaternion};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{
    text_anchor::{HPos, VPos},
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use std::fmt::Write;

/// The size of every figure, in pixels.
const SIZE: (u32, u32) = (720, 420);

/// Errors of exactly zero are drawn at this value on the log scale.
pub const ERROR_FLOOR: f64 = 1e-18;

/// A figure, ready to embed.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// A short identifier, used for anchors and file names.
    pub id: &'static str,
    /// The caption, one or two sentences.
    pub caption: String,
    /// The figure as a standalone SVG document.
    pub svg: String,
    /// The figure as a `tikzpicture` environment.
    pub tikz: String,
}

/// One rotation of the extraction sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorSample {
    /// `180° − θ`, in degrees.
    pub from_half_turn_deg: f64,
    /// The lecture's extraction: the largest component error (up to sign), or `None` when it
    /// refused the matrix.
    pub lecture: Option<f64>,
    /// The robust extraction's error.
    pub robust: Option<f64>,
    /// nalgebra's `from_rotation_matrix` error.
    pub nalgebra: Option<f64>,
}

fn big(n: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(n))
}

/// The exact error `max_i |a_i − q_i|`, minimised over the sign of `q`, as the nearest `f64`.
fn exact_error(a: &Quat<f64>, q: &[BigRational; 4]) -> Option<f64> {
    let got: Vec<BigRational> = a
        .to_array()
        .iter()
        .map(|x| BigRational::from_float(*x))
        .collect::<Option<_>>()?;
    let worst = |sign: i64| {
        got.iter()
            .zip(q)
            .map(|(g, e)| (g - e * big(sign)).abs())
            .fold(BigRational::zero(), |m, d| if d > m { d } else { m })
    };
    let (p, n) = (worst(1), worst(-1));
    Some(rational_to_f64(if p < n { &p } else { &n }))
}

/// The sweep of [`extraction_error`]: rotations about `(2, 3, 6)/7` by angles approaching a
/// half turn. The half angle `φ` has `cos φ = (1 − t²)/(1 + t²)`, `sin φ = 2t/(1 + t²)` with
/// `t = 1 − 1/m`, so `q_w = cos φ` falls to about `1/m`.
pub fn extraction_error_data() -> Vec<ErrorSample> {
    let axis = [big(2) / big(7), big(3) / big(7), big(6) / big(7)];
    let mut out = Vec::new();
    let mut last_m = 0i64;
    for j in 2..=62 {
        let m = 2f64.powf(j as f64 / 2.0).round() as i64;
        if m == last_m {
            continue;
        }
        last_m = m;
        let t = big(1) - BigRational::new(BigInt::from(1), BigInt::from(m));
        let d = big(1) + &t * &t;
        let c = (big(1) - &t * &t) / &d;
        let s = (big(2) * &t) / &d;
        let q = [&axis[0] * &s, &axis[1] * &s, &axis[2] * &s, c.clone()];
        let qe = Quat::new(ex(&q[0]), ex(&q[1]), ex(&q[2]), ex(&q[3]));
        let exact_m = matrix(&qe);
        let mf: Mat<f64> = exact_m.map(|e| {
            e.as_rational()
                .map_or(f64::NAN, |r| rational_to_f64(&r.to_big()))
        });
        let lecture = quat_from_matrix(&mf)
            .ok()
            .and_then(|x| exact_error(&x.q, &q));
        let robust = quat_from_matrix_robust(&mf)
            .ok()
            .and_then(|x| exact_error(&x, &q));
        let nalgebra = mf.to_matrix3().ok().and_then(|m3| {
            let u = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m3));
            exact_error(&Quat::from_unit_quaternion(&u), &q)
        });
        let w = rational_to_f64(&c);
        out.push(ErrorSample {
            from_half_turn_deg: 2.0 * w.asin().to_degrees(),
            lecture,
            robust,
            nalgebra,
        });
    }
    out
}

fn ex(r: &BigRational) -> Ex {
    Ex::rational(Q::from_big(r.clone()))
}

/// A path in the plane.
pub type Path2 = Vec<(f64, f64)>;

/// Picks one method's error from a sample.
type Pick = fn(&ErrorSample) -> Option<f64>;

/// The keyframe paths of [`interpolation_paths`]: the image of `p = (1, 0, 0)` at `n + 1`
/// evenly spaced times, under Euler-angle lerp `R_x(90° t) R_y(90° t)` and under slerp from
/// the identity to `(1, 1, 1, 1)/2`, projected onto the plane orthogonal to `(1, 1, 1)`.
pub fn interpolation_data(n: usize) -> (Path2, Path2) {
    let p = Vec3::new(1.0, 0.0, 0.0);
    let project = |v: &Vec3<f64>| {
        let e1 = (v.x - v.y) / 2f64.sqrt();
        let e2 = (v.x + v.y - 2.0 * v.z) / 6f64.sqrt();
        (e1, e2)
    };
    let q0 = Quat::new(0.0, 0.0, 0.0, 1.0);
    let q1 = Quat::new(0.5, 0.5, 0.5, 0.5);
    let mut euler = Vec::new();
    let mut slerp = Vec::new();
    for i in 0..=n {
        let t = i as f64 / n.max(1) as f64;
        let a = (90.0 * t).to_radians();
        let r = rot_x(a.cos(), a.sin()).mul(&rot_y(a.cos(), a.sin()));
        if let Ok(v) = r.and_then(|r| r.mul_vec3(&p)) {
            euler.push(project(&v));
        }
        slerp.push(project(&slerp_f64(&q0, &q1, t).rotate_vector(&p)));
    }
    (euler, slerp)
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_extraction<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    data: &[ErrorSample],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let xs: Vec<f64> = data.iter().map(|s| s.from_half_turn_deg).collect();
    let x_min = xs.iter().cloned().fold(f64::INFINITY, f64::min).max(1e-12);
    let x_max = xs.iter().cloned().fold(0.0, f64::max).max(x_min * 10.0);
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d((x_min..x_max).log_scale(), (ERROR_FLOOR..1.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("180° − θ (degrees)")
        .y_desc("largest component error")
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    let series: [(&str, RGBColor, Pick); 3] = [
        (
            "lecture's extraction (divides by 4 q_w)",
            RGBColor(200, 30, 30),
            |s| s.lecture,
        ),
        (
            "robust extraction (largest diagonal branch)",
            RGBColor(20, 110, 40),
            |s| s.robust,
        ),
        (
            "nalgebra from_rotation_matrix",
            RGBColor(30, 70, 200),
            |s| s.nalgebra,
        ),
    ];
    for (label, color, pick) in series {
        let pts: Vec<(f64, f64)> = data
            .iter()
            .filter_map(|s| pick(s).map(|e| (s.from_half_turn_deg, e.max(ERROR_FLOOR))))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), Color::stroke_width(&color, 2)))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&color, 2))
            });
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 2, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

fn draw_paths<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    euler: &[(f64, f64)],
    slerp: &[(f64, f64)],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(-0.85f64..0.85f64, 0.3f64..1.0f64)?;
    chart
        .configure_mesh()
        .x_desc("along (1, −1, 0)/√2")
        .y_desc("along (1, 1, −2)/√6")
        .x_label_formatter(&|x| format!("{x:.1}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .draw()?;
    let red = RGBColor(200, 30, 30);
    let blue = RGBColor(30, 70, 200);
    for (label, color, pts) in [
        ("Euler-angle lerp R_x(90° t) R_y(90° t)", red, euler),
        ("slerp from 1 to (1, 1, 1, 1)/2", blue, slerp),
    ] {
        chart
            .draw_series(LineSeries::new(
                pts.to_vec(),
                Color::stroke_width(&color, 2),
            ))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&color, 2))
            });
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerMiddle)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// The extraction-error figure.
pub fn extraction_error() -> Result<Figure, String> {
    let data = extraction_error_data();
    let mut svg = String::new();
    draw_extraction(
        SVGBackend::with_string(&mut svg, SIZE).into_drawing_area(),
        &data,
    )
    .map_err(|e| format!("cannot draw the figure: {e}"))?;
    let mut tikz = String::new();
    draw_extraction(TikzBackend::new(&mut tikz, SIZE).into_drawing_area(), &data)
        .map_err(|e| format!("cannot draw the figure: {e}"))?;
    let worst = data.iter().filter_map(|s| s.lecture).fold(0.0, f64::max);
    let robust = data.iter().filter_map(|s| s.robust).fold(0.0, f64::max);
    let refused = data.iter().filter(|s| s.lecture.is_none()).count();
    let refused = match refused {
        0 => String::new(),
        1 => " Closest to 180° its curve stops: there the rounded trace is exactly −1 and the formula divides by zero.".to_string(),
        n => format!(" At {n} angles its curve has gaps: there the rounded trace is exactly −1 and the formula divides by zero."),
    };
    let caption = format!(
        "The f64 error of three matrix → quaternion extractions against the exact quaternion, for rational rotations about (2, 3, 6)/7 approaching a half turn. \
         The lecture's extraction divides by 4 q_w, and q_w = √(1 + trace)/2 loses its digits as the trace approaches −1: its error grows to {worst:.1e}. \
         {refused} The robust extraction stays below {robust:.1e}, and so does nalgebra's. Errors of exactly 0 are drawn at 10⁻¹⁸."
    );
    Ok(Figure {
        id: "extraction-error",
        caption,
        svg: strip_xml_decl(svg),
        tikz,
    })
}

/// The keyframe-interpolation figure.
pub fn interpolation_paths() -> Result<Figure, String> {
    let (euler, slerp) = interpolation_data(10);
    let mut svg = String::new();
    draw_paths(
        SVGBackend::with_string(&mut svg, SIZE).into_drawing_area(),
        &euler,
        &slerp,
    )
    .map_err(|e| format!("cannot draw the figure: {e}"))?;
    let mut tikz = String::new();
    draw_paths(
        TikzBackend::new(&mut tikz, SIZE).into_drawing_area(),
        &euler,
        &slerp,
    )
    .map_err(|e| format!("cannot draw the figure: {e}"))?;
    let caption = "The path of the point (1, 0, 0) between the keyframes identity and R_x(90°) R_y(90°), seen along the axis (1, 1, 1), \
                   with a dot at every tenth of the time. Slerp moves it along a circular arc at constant speed; lerp of the Euler angles \
                   takes another path at a varying speed, and its halfway frame R_x(45°) R_y(45°) is a different orientation."
        .to_string();
    Ok(Figure {
        id: "interpolation-paths",
        caption,
        svg: strip_xml_decl(svg),
        tikz,
    })
}

/// The SVG without an XML declaration, so that it can be embedded inline in HTML.
fn strip_xml_decl(svg: String) -> String {
    match svg.strip_prefix("<?xml") {
        Some(rest) => rest
            .split_once("?>")
            .map_or(svg.clone(), |(_, r)| r.trim_start().to_string()),
        None => svg,
    }
}

// ---------------------------------------------------------------------------------------------
// A plotters backend that writes TikZ commands.

/// A `plotters` backend writing a `tikzpicture`, one pixel being 0.018 cm (a 720-pixel figure is
/// about 13 cm wide).
pub struct TikzBackend<'a> {
    out: &'a mut String,
    size: (u32, u32),
    body: String,
    started: bool,
}

impl<'a> TikzBackend<'a> {
    /// A backend that writes into `out` when presented.
    pub fn new(out: &'a mut String, size: (u32, u32)) -> Self {
        TikzBackend {
            out,
            size,
            body: String::new(),
            started: false,
        }
    }
}

/// The error type of [`TikzBackend`] (it never fails).
#[derive(Debug)]
pub struct TikzError;

impl std::fmt::Display for TikzError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "tikz backend error")
    }
}

impl std::error::Error for TikzError {}

fn color(c: BackendColor) -> String {
    let (r, g, b) = c.rgb;
    let mut s = format!("color={{rgb,255:red,{r};green,{g};blue,{b}}}");
    if c.alpha < 1.0 {
        let _ = write!(s, ", opacity={:.2}", c.alpha);
    }
    s
}

fn pt(p: BackendCoord) -> String {
    format!("({},{})", p.0, p.1)
}

impl DrawingBackend for TikzBackend<'_> {
    type ErrorType = TikzError;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<TikzError>> {
        self.started = true;
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<TikzError>> {
        if !self.started {
            return Ok(());
        }
        self.out.clear();
        self.out.push_str(
            "\\begin{tikzpicture}[x=0.018cm, y=-0.018cm, line cap=round, line join=round]\n",
        );
        self.out.push_str(&self.body);
        self.out.push_str("\\end{tikzpicture}\n");
        self.started = false;
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        p: BackendCoord,
        c: BackendColor,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if c.alpha > 0.0 {
            let _ = writeln!(
                self.body,
                "\\fill[{}] ({},{}) rectangle ({},{});",
                color(c),
                p.0,
                p.1,
                p.0 + 1,
                p.1 + 1
            );
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        self.draw_path([from, to], style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        ul: BackendCoord,
        br: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let cmd = if fill { "fill" } else { "draw" };
        let _ = writeln!(
            self.body,
            "\\{cmd}[{}, line width={}] {} rectangle {};",
            color(style.color()),
            width(style),
            pt(ul),
            pt(br)
        );
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let pts: Vec<String> = path.into_iter().map(pt).collect();
        if pts.len() >= 2 {
            let _ = writeln!(
                self.body,
                "\\draw[{}, line width={}] {};",
                color(style.color()),
                width(style),
                pts.join(" -- ")
            );
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let cmd = if fill { "fill" } else { "draw" };
        let _ = writeln!(
            self.body,
            "\\{cmd}[{}] {} circle ({});",
            color(style.color()),
            pt(c),
            r
        );
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let pts: Vec<String> = vert.into_iter().map(pt).collect();
        if pts.len() >= 3 {
            let _ = writeln!(
                self.body,
                "\\fill[{}] {} -- cycle;",
                color(style.color()),
                pts.join(" -- ")
            );
        }
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<TikzError>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let a = style.anchor();
        let h = match a.h_pos {
            HPos::Left => "west",
            HPos::Right => "east",
            HPos::Center => "",
        };
        let v = match a.v_pos {
            VPos::Top => "north",
            VPos::Bottom => "south",
            VPos::Center => "",
        };
        let anchor = match (v, h) {
            ("", "") => "center".to_string(),
            ("", h) => h.to_string(),
            (v, "") => v.to_string(),
            (v, h) => format!("{v} {h}"),
        };
        let rotate = match style.transform() {
            FontTransform::Rotate90 => -90,
            FontTransform::Rotate180 => 180,
            FontTransform::Rotate270 => 90,
            _ => 0,
        };
        // The font size in pixels, at 0.018 cm a pixel, in points (1 cm ≈ 28.45 pt).
        let size = (style.size() * 0.018 * 28.45).clamp(4.0, 14.0);
        let _ = writeln!(
            self.body,
            "\\node[{}, anchor={anchor}, rotate={rotate}, inner sep=0pt, font=\\fontsize{{{size:.1}}}{{{:.1}}}\\selectfont] at {} {{{}}};",
            color(style.color()),
            size * 1.2,
            pt(pos),
            super::math::tex_escape(text)
        );
        Ok(())
    }
}

fn width<S: BackendStyle>(style: &S) -> String {
    format!(
        "{:.2}pt",
        style.stroke_width().max(1) as f64 * 0.018 * 28.45
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lecture_extraction_loses_digits_near_a_half_turn() {
        let data = extraction_error_data();
        assert!(data.len() > 20);
        let worst = data.iter().filter_map(|s| s.lecture).fold(0.0, f64::max);
        let robust = data.iter().filter_map(|s| s.robust).fold(0.0, f64::max);
        let nalgebra = data.iter().filter_map(|s| s.nalgebra).fold(0.0, f64::max);
        assert!(worst > 1e-3, "lecture error {worst}");
        assert!(
            robust < 1e-15 && nalgebra < 1e-15,
            "robust {robust}, nalgebra {nalgebra}"
        );
        assert!(data
            .iter()
            .all(|s| s.robust.is_some() && s.nalgebra.is_some()));
    }

    #[test]
    fn slerp_and_euler_lerp_agree_only_at_the_keyframes() {
        let (e, s) = interpolation_data(2);
        let d = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
        assert!(d(e[0], s[0]) < 1e-12 && d(e[2], s[2]) < 1e-12);
        assert!(d(e[1], s[1]) > 0.05);
    }
}
