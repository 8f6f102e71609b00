//! The `figure` statement: the data a figure carries (checked against the mathematics it
//! plots), the SVG and TikZ drawn from it (one dot per sample, and TikZ that compiles with
//! `pdflatex`), Markdown's SVG files beside the document, and that a figure changes nothing in
//! the JSON report or the verdicts.

mod common;

use quatlab::check::{check_source, exit_code, FileTrace, Item};
use quatlab::figure::{Figure, Panel, Style3};
use quatlab::handout::{render, render_md_with_files, Format, Handout, Options};
use quatlab::render::figures::{svg, svg_color, tikz};
use quatlab::render::json_report;
use std::path::Path;
use std::process::Command;

fn figures(t: &FileTrace) -> Vec<&Figure> {
    t.items
        .iter()
        .filter_map(|i| match i {
            Item::Figure(f) => Some(f),
            _ => None,
        })
        .collect()
}

fn one_figure(src: &str) -> Figure {
    let t = check_source("figure.proof", src);
    assert_eq!(
        exit_code(std::slice::from_ref(&t)),
        0,
        "{}",
        quatlab::render::text_file(&t)
    );
    let f = figures(&t);
    assert_eq!(f.len(), 1, "{}", quatlab::render::text_file(&t));
    f[0].clone()
}

/// Each curve's samples with a value (a gap is not a sample).
fn curve_points(f: &Figure, panel: usize) -> Vec<Vec<(f64, f64)>> {
    match &f.panels[panel] {
        Panel::Plot(p) => p
            .curves
            .iter()
            .map(|c| {
                c.points
                    .iter()
                    .filter_map(|(x, y)| y.map(|y| (*x, y)))
                    .collect()
            })
            .collect(),
        Panel::Space(_) => panic!("panel {panel} is not a plot"),
    }
}

const EXTRACTION: &str = "angle θ\nfigure extraction_error(axis_angle([2, 3, 6]/7, θ), θ from 0° to 180° in 30 steps)\nclaim 1 = 1\n";

#[test]
fn the_extraction_figure_measures_both_extractions_against_the_exact_quaternion() {
    let f = one_figure(EXTRACTION);
    let c = curve_points(&f, 0);
    assert_eq!(c.len(), 2);
    // 31 evenly spaced samples; at exactly 180° the lecture's extraction divides by q_w = 0,
    // so its curve has one gap there and the robust one none.
    assert_eq!(c[0].len(), 30);
    assert_eq!(c[1].len(), 31);
    let xs: Vec<f64> = c[1].iter().map(|p| p.0).collect();
    for (k, x) in xs.iter().enumerate() {
        assert!((x - 6.0 * k as f64).abs() < 1e-9, "sample {k} at {x}°");
    }
    // The robust extraction stays at the rounding level of the matrix; the lecture's grows as
    // q_w = cos(θ/2) falls.
    assert!(c[1].iter().all(|p| p.1 < 1e-15), "{:?}", c[1]);
    let (first, last) = (c[0][1].1, c[0][29].1);
    assert!(last > first, "lecture {first} then {last}");
}

#[test]
fn approaching_a_half_turn_the_lecture_extraction_loses_its_digits() {
    let f = one_figure(
        "angle θ\nfigure extraction_error(axis_angle([1, 2, 2]/3, θ), θ from 90° towards 180°)\nclaim 1 = 1\n",
    );
    let c = curve_points(&f, 0);
    let Panel::Plot(p) = &f.panels[0] else {
        panic!("not a plot")
    };
    assert!(p.x_log && p.y_log);
    // The horizontal axis is the distance to 180°: 90° at first, halving every two samples.
    let xs: Vec<f64> = c[1].iter().map(|p| p.0).collect();
    assert!(
        (xs[0] - 90.0).abs() < 1e-9 && (xs[2] - 45.0).abs() < 1e-9,
        "{xs:?}"
    );
    let worst = c[0].iter().map(|p| p.1).fold(0.0, f64::max);
    let robust = c[1].iter().map(|p| p.1).fold(0.0, f64::max);
    assert!(worst > 1e-4, "lecture {worst}");
    assert!(robust < 1e-15, "robust {robust}");
}

#[test]
fn slerp_turns_at_a_constant_rate_and_euler_lerp_does_not_follow_it() {
    // The lecture's keys: the identity and R_x(90°) R_y(90°), a 120° turn about [1, 1, 1]/√3.
    let f = one_figure(
        "figure interpolation(euler(\"XYZ\", 0°, 0°, 0°), euler(\"XYZ\", 90°, 90°, 0°), [1, 0, 0])\nclaim 1 = 1\n",
    );
    let speeds = curve_points(&f, 1);
    assert_eq!(speeds.len(), 2);
    // Along R_x(φ) R_y(φ) the angular velocity [1, cos φ, sin φ] has length √2, and φ = 90° t.
    for (_, w) in &speeds[0] {
        assert!((w - 90.0 * 2f64.sqrt()).abs() < 1e-3, "euler {w}");
    }
    for (_, w) in &speeds[1] {
        assert!((w - 120.0).abs() < 1e-3, "slerp {w}");
    }
    let Panel::Space(s) = &f.panels[0] else {
        panic!("not a space panel")
    };
    let (euler, slerp) = (&s.paths[0].points, &s.paths[1].points);
    assert_eq!(euler.len(), slerp.len());
    let d = |a: &[f64; 3], b: &[f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let n = euler.len() - 1;
    // Both start at the point and end at its image under key 1, [0, 1, 0], and differ between.
    assert!(d(&euler[0], &[1.0, 0.0, 0.0]) < 1e-12);
    assert!(d(&euler[n], &slerp[n]) < 1e-12);
    assert!(d(&euler[n], &[0.0, 1.0, 0.0]) < 1e-12, "{:?}", euler[n]);
    assert!(d(&euler[n / 2], &slerp[n / 2]) > 0.05);
}

#[test]
fn the_rotation_figure_draws_v_its_image_the_axis_and_the_arc() {
    let f = one_figure("figure rotation(axis_angle([1, 1, 1]/√3, 120°), [1, 0, 0])\nclaim 1 = 1\n");
    assert!(f.caption.contains("q v q* = [0, 1, 0]"), "{}", f.caption);
    let Panel::Space(s) = &f.panels[0] else {
        panic!("not a space panel")
    };
    let styles: Vec<Style3> = s.paths.iter().map(|p| p.style).collect();
    assert_eq!(
        styles,
        [Style3::Dashed, Style3::Line, Style3::Arrow, Style3::Arrow]
    );
    let image = s.paths[3].points[1];
    assert!((image[0]).abs() < 1e-15 && (image[1] - 1.0).abs() < 1e-15 && image[2].abs() < 1e-15);
    // The arc keeps its distance to the axis and ends at the image.
    let arc = &s.paths[1].points;
    let along = |p: &[f64; 3]| (p[0] + p[1] + p[2]) / 3f64.sqrt();
    for p in arc {
        assert!((along(p) - along(&[1.0, 0.0, 0.0])).abs() < 1e-12);
    }
    let end = arc[arc.len() - 1];
    assert!((end[1] - 1.0).abs() < 1e-12 && end[0].abs() < 1e-12);
}

#[test]
fn the_svg_has_one_dot_per_sample_in_each_series_colour_and_the_tikz_too() {
    let f = one_figure(EXTRACTION);
    let drawn = svg(&f).unwrap_or_else(|e| panic!("{e}"));
    assert!(drawn.starts_with("<svg"));
    // A dot is the only shape filled with a series' colour (lines and legends are stroked).
    let dots = |k: usize| drawn.matches(&format!("fill=\"{}\"", svg_color(k))).count();
    assert_eq!(dots(0), 30, "the lecture's samples");
    assert_eq!(dots(1), 31, "the robust samples");
    let pic = tikz(&f).unwrap_or_else(|e| panic!("{e}"));
    assert!(pic.starts_with("\\begin{tikzpicture}"));
    assert_eq!(pic.matches("circle (2)").count(), 61);
}

const ALL_KINDS: &str = "title: Three figures\nangle θ\nlet n = [2, 3, 6]/7\nquaternion q\nassume |q| = 1\nclaim |axis_angle(n, θ)|² = 1\nclaim q q* = 1\nclaim matrix(q) = matrix(-q)\n";
const FIGURE_LINES: &str = "figure extraction_error(axis_angle(n, θ), θ from 90° towards 180° in 24 steps)\nfigure interpolation(euler(\"ZYX\", 0°, 0°, 0°), euler(\"ZYX\", 90°, 45°, 30°))\nfigure rotation(axis_angle(n, 90°), [1, 0, 0])\n";

#[test]
fn a_figure_changes_nothing_in_the_json_report_but_its_own_field() {
    let without = check_source("f.proof", ALL_KINDS);
    let with = check_source("f.proof", &format!("{ALL_KINDS}{FIGURE_LINES}"));
    assert_eq!(figures(&with).len(), 3);
    assert_eq!(
        exit_code(std::slice::from_ref(&without)),
        exit_code(std::slice::from_ref(&with))
    );
    let a = json_report(std::slice::from_ref(&without));
    let mut b = json_report(std::slice::from_ref(&with));
    assert!(a["files"][0].get("figures").is_none());
    let listed = b["files"][0]["figures"].clone();
    assert_eq!(listed.as_array().map(Vec::len), Some(3), "{listed}");
    assert_eq!(listed[0]["line"], 9);
    assert_eq!(listed[2]["kind"], "rotation");
    if let Some(o) = b["files"][0].as_object_mut() {
        o.remove("figures");
    }
    assert_eq!(a, b);
}

#[test]
fn each_format_draws_the_figures_and_leaves_them_out_on_request() {
    let t = check_source("f.proof", &format!("{ALL_KINDS}{FIGURE_LINES}"));
    let h = Handout::new(vec![t.clone()], &Options::default());
    let html = render(&h, Format::Html);
    assert_eq!(html.matches("<figure id=\"f1-figure-").count(), 3);
    assert_eq!(
        html.matches("<figure id=").count(),
        html.matches("<svg").count()
    );
    let tex = render(&h, Format::Tex);
    assert_eq!(tex.matches("\\begin{tikzpicture}").count(), 3);
    let md = render(&h, Format::Md);
    assert_eq!(md.matches("](<data:image/svg+xml;base64,").count(), 3);
    let (md, files) = render_md_with_files(&h, "notes");
    assert_eq!(files.len(), 3);
    for (name, contents) in &files {
        assert!(name.starts_with("notes-f1-figure-") && name.ends_with(".svg"));
        assert!(md.contains(&format!("](<{name}>)")));
        assert!(contents.starts_with("<svg"));
    }
    let none = Handout::new(
        vec![t],
        &Options {
            no_figures: true,
            ..Options::default()
        },
    );
    assert!(!render(&none, Format::Html).contains("<figure"));
}

#[test]
fn the_cli_writes_markdown_figures_beside_the_document() {
    let d = common::scratch("figures-md");
    std::fs::write(d.join("f.proof"), format!("{ALL_KINDS}{FIGURE_LINES}")).unwrap_or_default();
    let out = common::quatlab(
        &["handout", "f.proof", "--format", "md", "-o", "out/notes.md"],
        &{
            std::fs::create_dir_all(d.join("out")).unwrap_or_default();
            d.clone()
        },
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(d.join("out/notes.md")).unwrap_or_default();
    for line in [9, 10, 11] {
        let name = format!("notes-f1-figure-{line}.svg");
        assert!(md.contains(&format!("](<{name}>)")), "{md}");
        let svg = std::fs::read_to_string(d.join("out").join(&name)).unwrap_or_default();
        assert!(svg.starts_with("<svg"), "{name}");
    }
}

#[test]
fn the_figures_tikz_compiles_with_pdflatex() {
    let Some(bin) = common::require(
        &["pdflatex"],
        "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended texlive-pictures",
    ) else {
        return;
    };
    let d = common::scratch("figures-pdflatex");
    let t = check_source("f.proof", &format!("{ALL_KINDS}{FIGURE_LINES}"));
    let tex = render(&Handout::new(vec![t], &Options::default()), Format::Tex);
    let file = d.join("figures.tex");
    std::fs::write(&file, tex).unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(bin)
        .args([
            "-interaction=nonstopmode",
            "-halt-on-error",
            "-no-shell-escape",
        ])
        .arg(format!("-output-directory={}", d.display()))
        .arg(&file)
        .current_dir(&d)
        .output()
        .unwrap_or_else(|e| panic!("cannot run pdflatex: {e}"));
    let log = std::fs::read_to_string(d.join("figures.log")).unwrap_or_default();
    let errors: Vec<&str> = log.lines().filter(|l| l.starts_with('!')).collect();
    assert!(
        out.status.success() && errors.is_empty(),
        "{errors:#?}\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(Path::new(&d.join("figures.pdf")).exists());
}
