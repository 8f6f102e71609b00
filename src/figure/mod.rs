//! Figures as data: what a `figure` statement plots, computed by the checker
//! (`check/figure.rs`) from the file's own values and carried in its trace. The writers in
//! [`crate::render`] only draw it.
//!
//! A figure is one or more panels: a [`Plot`] of curves in the plane (linear or logarithmic
//! axes), or a [`Space`] of paths and arrows in 3D, which the writers project.

use serde::Serialize;

/// A figure of a file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    /// The 1-based line of its `figure` statement.
    pub line: usize,
    /// The kind's name (`extraction_error`, `interpolation`, `rotation`).
    pub kind: String,
    /// The statement's arguments as written.
    pub source: String,
    /// A short title.
    pub title: String,
    /// The caption: what is plotted, what is compared and how it was computed.
    pub caption: String,
    /// The panels, side by side.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// An anchor for the figure, unique in its file.
    pub fn anchor(&self) -> String {
        format!("figure-{}", self.line)
    }

    /// The number of series over all panels.
    pub fn series(&self) -> usize {
        self.panels
            .iter()
            .map(|p| match p {
                Panel::Plot(p) => p.curves.len(),
                Panel::Space(s) => s.paths.len(),
            })
            .sum()
    }

    /// The number of data points over all panels (a gap in a curve is not a point).
    pub fn points(&self) -> usize {
        self.panels
            .iter()
            .map(|p| match p {
                Panel::Plot(p) => p
                    .curves
                    .iter()
                    .map(|c| c.points.iter().filter(|(_, y)| y.is_some()).count())
                    .sum::<usize>(),
                Panel::Space(s) => s.paths.iter().map(|p| p.points.len()).sum(),
            })
            .sum()
    }

    /// One line saying what the figure holds, for the text report.
    pub fn summary(&self) -> String {
        format!(
            "{} ({} series, {} points)",
            self.title,
            self.series(),
            self.points()
        )
    }
}

/// One panel of a figure.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "panel", rename_all = "lowercase")]
pub enum Panel {
    /// Curves in the plane.
    Plot(Plot),
    /// Paths and arrows in space.
    Space(Space),
}

/// Curves in the plane.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plot {
    /// The label of the horizontal axis.
    pub x_label: String,
    /// The label of the vertical axis.
    pub y_label: String,
    /// Whether the horizontal axis is logarithmic.
    pub x_log: bool,
    /// Whether the vertical axis is logarithmic.
    pub y_log: bool,
    /// On a logarithmic vertical axis, where values below it (an error of exactly 0) are drawn.
    pub y_floor: Option<f64>,
    /// The curves.
    pub curves: Vec<Curve>,
}

/// A curve: `(x, y)` samples; a `y` of `None` is a gap (no value there).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    /// Its legend.
    pub label: String,
    /// The samples, in order of `x`.
    pub points: Vec<(f64, Option<f64>)>,
}

/// Paths and arrows in space, seen in an oblique parallel projection.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Space {
    /// The radius of the reference sphere drawn around the origin (with the coordinate axes).
    pub radius: f64,
    /// The paths.
    pub paths: Vec<Path3>,
}

/// How a path in space is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Style3 {
    /// A polyline with a dot at every point.
    Dotted,
    /// A polyline without dots.
    Line,
    /// An arrow from the first point to the last.
    Arrow,
    /// A dashed line (an axis through the origin).
    Dashed,
}

/// A path in space.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Path3 {
    /// Its legend.
    pub label: String,
    /// How it is drawn.
    pub style: Style3,
    /// Its points.
    pub points: Vec<[f64; 3]>,
}
