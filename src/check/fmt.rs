//! Number formatting of the trace: components of a value and `f64` values.

use super::decide::Shape;

pub(super) fn show_components(parts: &[String], shape: Shape) -> String {
    match shape {
        Shape::Scalar => parts.first().cloned().unwrap_or_default(),
        Shape::Vector => format!("[{}]", parts.join(", ")),
        Shape::Quat => format!("({})", parts.join(", ")),
        Shape::Matrix(r, c) => {
            let rows: Vec<String> = (0..r)
                .map(|i| format!("[{}]", parts[i * c..(i + 1) * c].join(", ")))
                .collect();
            format!("[{}]", rows.join(", "))
        }
    }
}

pub(super) fn fmt_f64(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

/// A difference in scientific notation with two significant digits.
pub fn fmt_diff(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 {
        fmt_f64(x)
    } else {
        format!("{x:.1e}")
    }
}
