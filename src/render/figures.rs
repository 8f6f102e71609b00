//! Drawing figures: the data of a [`Figure`] (computed by the checker, carried in the trace)
//! drawn with `plotters`, once to SVG (for HTML and Markdown) and once to TikZ (for LaTeX),
//! from the same drawing code. Nothing here evaluates the file: a plot's logarithmic axes and a
//! space panel's oblique projection are all it computes.

use crate::figure::{Curve, Figure, Panel, Path3, Plot, Space, Style3};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{
    text_anchor::{HPos, VPos},
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use std::fmt::{self, Write};

/// The height of every figure, and the width of one panel, in pixels.
const HEIGHT: u32 = 420;
const PANEL_WIDTH: u32 = 480;
const SINGLE_WIDTH: u32 = 720;

/// The colours of the series, in order.
const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 70, 200),
    RGBColor(20, 110, 40),
    RGBColor(140, 60, 170),
    RGBColor(200, 120, 0),
    RGBColor(90, 90, 90),
];

/// The colour of series `k` as SVG writes it (`#C81E1E`).
pub fn svg_color(k: usize) -> String {
    let RGBColor(r, g, b) = PALETTE[k % PALETTE.len()];
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// The size of a figure in pixels.
fn size(f: &Figure) -> (u32, u32) {
    match f.panels.as_slice() {
        [Panel::Space(_)] => (PANEL_WIDTH, HEIGHT),
        [] | [_] => (SINGLE_WIDTH, HEIGHT),
        ps => (PANEL_WIDTH * ps.len() as u32, HEIGHT),
    }
}

/// Why a figure could not be drawn; its `Display` is the message the handout shows in its
/// place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DrawError {
    /// The drawing backend failed (its own message, which depends on the backend).
    Backend {
        /// The figure's line.
        line: usize,
        /// What the backend said.
        message: String,
    },
}

impl fmt::Display for DrawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DrawError::Backend { line, message } => {
                write!(f, "cannot draw the figure on line {line}: {message}")
            }
        }
    }
}

impl std::error::Error for DrawError {}

impl DrawError {
    fn backend(f: &Figure, e: impl fmt::Display) -> DrawError {
        DrawError::Backend {
            line: f.line,
            message: e.to_string(),
        }
    }
}

/// The figure as a standalone SVG document without an XML declaration (so that it can be
/// embedded inline in HTML).
pub fn svg(f: &Figure) -> Result<String, DrawError> {
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, size(f)).into_drawing_area(),
        f,
    )
    .map_err(|e| DrawError::backend(f, e))?;
    Ok(strip_xml_decl(out))
}

/// The figure as a `tikzpicture` environment.
pub fn tikz(f: &Figure) -> Result<String, DrawError> {
    let mut out = String::new();
    draw(TikzBackend::new(&mut out, size(f)).into_drawing_area(), f)
        .map_err(|e| DrawError::backend(f, e))?;
    Ok(out)
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, f: &Figure) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let areas = root.split_evenly((1, f.panels.len().max(1)));
    // Colours restart in every panel, so that the same method has the same colour in each.
    for (panel, area) in f.panels.iter().zip(areas) {
        let mut color = 0;
        match panel {
            Panel::Plot(p) => plot(&area, p, &mut color)?,
            Panel::Space(s) => space(&area, s, &mut color)?,
        }
    }
    root.present()?;
    Ok(())
}

/// `log10` on a logarithmic axis.
fn axis(v: f64, log: bool) -> f64 {
    if log {
        v.log10()
    } else {
        v
    }
}

fn bounds(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        let pad = 0.5 * hi.abs().max(1.0);
        return Some((lo - pad, hi + pad));
    }
    Some((lo, hi))
}

/// The samples of a curve on the plot's axes, split at its gaps.
fn segments(c: &Curve, p: &Plot) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (x, y) in &c.points {
        match y {
            Some(y) => {
                let y = match p.y_floor {
                    Some(fl) if p.y_log => y.max(fl),
                    _ => *y,
                };
                let pt = (axis(*x, p.x_log), axis(y, p.y_log));
                if pt.0.is_finite() && pt.1.is_finite() {
                    if let Some(last) = out.last_mut() {
                        last.push(pt);
                    }
                }
            }
            None => out.push(Vec::new()),
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

fn tick(v: f64, log: bool) -> String {
    if log {
        if (v - v.round()).abs() < 1e-9 {
            format!("1e{}", v.round() as i64)
        } else {
            String::new()
        }
    } else if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-2) {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn plot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Plot,
    color: &mut usize,
) -> DrawResult<DB> {
    let segs: Vec<Vec<Vec<(f64, f64)>>> = p.curves.iter().map(|c| segments(c, p)).collect();
    let all = || segs.iter().flatten().flatten();
    let (x0, x1) = bounds(all().map(|q| q.0)).unwrap_or((0.0, 1.0));
    let (mut y0, mut y1) = bounds(all().map(|q| q.1)).unwrap_or((0.0, 1.0));
    if p.y_log {
        y0 = y0.floor();
        y1 = y1.ceil().max(y0 + 1.0);
    } else {
        // Room below, and above for the legend.
        let pad = 0.08 * (y1 - y0);
        y0 = if y0 >= 0.0 && y0 - pad < 0.0 {
            0.0
        } else {
            y0 - pad
        };
        y1 += 3.0 * pad;
    }
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (xl, yl) = (p.x_log, p.y_log);
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_label_formatter(&|v| tick(*v, xl))
        .y_label_formatter(&|v| tick(*v, yl))
        .draw()?;
    for (curve, segs) in p.curves.iter().zip(&segs) {
        let c = PALETTE[*color % PALETTE.len()];
        *color += 1;
        let mut labelled = false;
        for seg in segs {
            let s = chart.draw_series(LineSeries::new(seg.clone(), Color::stroke_width(&c, 2)))?;
            if !labelled {
                labelled = true;
                s.label(curve.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&c, 2))
                });
            }
            chart.draw_series(seg.iter().map(|q| Circle::new(*q, 2, c.filled())))?;
        }
    }
    let corner = emptiest_corner(all().copied(), (x0, x1), (y0, y1));
    chart
        .configure_series_labels()
        .position(corner)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The corner of the plot whose region (two fifths of the width, a third of the height) holds
/// the fewest samples: where the legend hides the least.
fn emptiest_corner(
    pts: impl Iterator<Item = (f64, f64)>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let mut counts = [0usize; 4];
    for (x, y) in pts {
        let fx = (x - x0) / (x1 - x0);
        let fy = (y - y0) / (y1 - y0);
        let (left, right) = (fx <= 0.45, fx >= 0.55);
        let (low, high) = (fy <= 0.4, fy >= 0.6);
        for (k, hit) in [high && left, high && right, low && left, low && right]
            .into_iter()
            .enumerate()
        {
            if hit {
                counts[k] += 1;
            }
        }
    }
    let order = [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ];
    let best = (0..4).min_by_key(|k| counts[*k]).unwrap_or(0);
    order[best].clone()
}

/// A view of a space panel: `z` up, seen from an azimuth and an elevation (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
struct View {
    right: [f64; 3],
    up: [f64; 3],
}

impl View {
    fn new(azimuth_deg: f64, elevation_deg: f64) -> View {
        let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        View {
            right: [-az.sin(), az.cos(), 0.0],
            up: [-el.sin() * az.cos(), -el.sin() * az.sin(), el.cos()],
        }
    }

    /// The parallel projection of `p` onto the screen.
    fn project(&self, p: &[f64; 3]) -> (f64, f64) {
        let dot = |a: &[f64; 3]| a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
        (dot(&self.right), dot(&self.up))
    }

    /// How much of its length the shortest arrow or axis keeps on the screen.
    fn score(&self, s: &Space) -> f64 {
        s.paths
            .iter()
            .filter(|p| matches!(p.style, Style3::Arrow | Style3::Dashed))
            .filter_map(|p| {
                let (a, b) = (p.points.first()?, p.points.last()?);
                let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if len < 1e-12 {
                    return None;
                }
                let (x, y) = self.project(&d);
                Some(x.hypot(y) / len)
            })
            .fold(1.0, f64::min)
    }
}

/// The view of a space panel: from azimuth 35° and elevation 20°, unless an arrow or an axis
/// would be seen nearly end-on there; then the view among a few others that shows them best.
fn choose_view(s: &Space) -> View {
    let default = View::new(35.0, 20.0);
    if default.score(s) >= 0.6 {
        return default;
    }
    let mut best = (default.score(s), default);
    for az in [65.0, 95.0, 125.0, 155.0, -25.0, -55.0, -85.0, 5.0] {
        for el in [20.0, 35.0] {
            let v = View::new(az, el);
            let sc = v.score(s);
            if sc > best.0 + 1e-9 {
                best = (sc, v);
            }
        }
    }
    best.1
}

fn space<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Space,
    color: &mut usize,
) -> DrawResult<DB> {
    let r = if s.radius.is_finite() && s.radius > 0.0 {
        s.radius
    } else {
        1.0
    };
    // Equal units on both axes.
    let (w, h) = area.dim_in_pixel();
    let half_h = 1.45 * r;
    let half_w = half_h * f64::from(w.max(1)) / f64::from(h.max(1));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .build_cartesian_2d(-half_w..half_w, -half_h..half_h)?;
    let view = choose_view(s);
    let project = |p: &[f64; 3]| view.project(p);
    let grey = RGBColor(170, 170, 170);
    let light = RGBColor(215, 215, 215);
    // The outline of the sphere, its equator and the coordinate axes.
    let circle = |f: &dyn Fn(f64) -> [f64; 3]| -> Vec<(f64, f64)> {
        (0..=96)
            .map(|k| project(&f(f64::from(k) * std::f64::consts::TAU / 96.0)))
            .collect()
    };
    chart.draw_series(std::iter::once(PathElement::new(
        (0..=96)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 96.0;
                (r * a.cos(), r * a.sin())
            })
            .collect::<Vec<_>>(),
        Color::stroke_width(&light, 1),
    )))?;
    chart.draw_series(std::iter::once(PathElement::new(
        circle(&|a| [r * a.cos(), r * a.sin(), 0.0]),
        Color::stroke_width(&light, 1),
    )))?;
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let mut e = [0.0; 3];
        e[k] = 1.2 * r;
        let tip = project(&e);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), tip],
            Color::stroke_width(&grey, 1),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            name.to_string(),
            tip,
            ("sans-serif", 16).into_font().color(&grey),
        )))?;
    }
    for path in &s.paths {
        let c = PALETTE[*color % PALETTE.len()];
        *color += 1;
        path_elements(&mut chart, path, c, r, &view)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

type Chart2<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn path_elements<DB: DrawingBackend>(
    chart: &mut Chart2<'_, DB>,
    path: &Path3,
    c: RGBColor,
    r: f64,
    view: &View,
) -> DrawResult<DB> {
    let pts: Vec<(f64, f64)> = path.points.iter().map(|p| view.project(p)).collect();
    let legend_line = move |(x, y): (i32, i32)| {
        PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&c, 2))
    };
    match path.style {
        Style3::Dotted | Style3::Line => {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts.clone(),
                    Color::stroke_width(&c, 2),
                )))?
                .label(path.label.as_str())
                .legend(legend_line);
            if path.style == Style3::Dotted {
                chart.draw_series(pts.iter().map(|q| Circle::new(*q, 3, c.filled())))?;
            }
        }
        Style3::Dashed => {
            let mut dashes = Vec::new();
            for w in pts.windows(2) {
                let (a, b) = (w[0], w[1]);
                for k in (0..24).step_by(2) {
                    let (t0, t1) = (f64::from(k) / 24.0, f64::from(k + 1) / 24.0);
                    dashes.push(PathElement::new(
                        vec![
                            (a.0 + (b.0 - a.0) * t0, a.1 + (b.1 - a.1) * t0),
                            (a.0 + (b.0 - a.0) * t1, a.1 + (b.1 - a.1) * t1),
                        ],
                        Color::stroke_width(&c, 2),
                    ));
                }
            }
            chart
                .draw_series(dashes)?
                .label(path.label.as_str())
                .legend(legend_line);
        }
        Style3::Arrow => {
            let (Some(a), Some(b)) = (pts.first().copied(), pts.last().copied()) else {
                return Ok(());
            };
            let mut parts = vec![PathElement::new(vec![a, b], Color::stroke_width(&c, 3))];
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            if len > 1e-9 * r {
                let head = (0.12 * r).min(0.5 * len);
                let (ux, uy) = (dx / len, dy / len);
                let wing = |sign: f64| {
                    let (ca, sa) = (0.42f64.cos(), sign * 0.42f64.sin());
                    let (wx, wy) = (ux * ca - uy * sa, ux * sa + uy * ca);
                    (b.0 - head * wx, b.1 - head * wy)
                };
                parts.push(PathElement::new(
                    vec![wing(1.0), b, wing(-1.0)],
                    Color::stroke_width(&c, 3),
                ));
            }
            chart
                .draw_series(parts)?
                .label(path.label.as_str())
                .legend(legend_line);
        }
    }
    Ok(())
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
struct TikzBackend<'a> {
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
struct TikzError;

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
    use crate::figure::{Curve, Plot};

    #[test]
    fn a_figure_that_cannot_be_drawn_says_where() {
        let e = DrawError::backend(&two_curves(), "the backend gave up");
        assert_eq!(
            e.to_string(),
            "cannot draw the figure on line 3: the backend gave up"
        );
        assert!(svg(&two_curves()).is_ok() && tikz(&two_curves()).is_ok());
    }

    fn two_curves() -> Figure {
        Figure {
            line: 3,
            kind: "extraction_error".into(),
            source: "extraction_error(…)".into(),
            title: "t".into(),
            caption: "c".into(),
            panels: vec![Panel::Plot(Plot {
                x_label: "x".into(),
                y_label: "y".into(),
                x_log: false,
                y_log: true,
                y_floor: Some(1e-18),
                curves: vec![
                    Curve {
                        label: "a".into(),
                        points: (0..10)
                            .map(|k| (f64::from(k), Some(10f64.powi(-k))))
                            .collect(),
                    },
                    Curve {
                        label: "b".into(),
                        points: (0..10)
                            .map(|k| (f64::from(k), if k == 4 { None } else { Some(0.0) }))
                            .collect(),
                    },
                ],
            })],
        }
    }

    #[test]
    fn a_dot_is_drawn_for_every_sample_and_none_for_a_gap() {
        let f = two_curves();
        let svg = svg(&f).unwrap_or_default();
        let dots = |k: usize| svg.matches(&format!("fill=\"{}\"", svg_color(k))).count();
        assert_eq!(dots(0), 10);
        assert_eq!(dots(1), 9);
        let tikz = tikz(&f).unwrap_or_default();
        assert!(tikz.starts_with("\\begin{tikzpicture}"));
        assert_eq!(tikz.matches("circle (2)").count(), 19);
    }
}
