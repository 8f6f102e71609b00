//! Number formatting of the trace: components of a value and `f64` values.

use super::sides::Shape;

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
        Shape::Angles(_) => {
            let angles: Vec<String> = parts
                .chunks(2)
                .map(|cs| format!("∠(cos {}, sin {})", cs[0], cs.get(1).map_or("?", |s| s)))
                .collect();
            format!("[{}]", angles.join(", "))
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

/// The longest run of digits the text report and handouts show in full; the JSON report always
/// carries the exact value.
pub const MAX_SHOWN_DIGITS: usize = 40;

/// `text` with every run of more than [`MAX_SHOWN_DIGITS`] decimal digits shortened to its
/// first and last four digits and its length: `1234…5678 (3011 digits)`. A witness such as
/// `(2^1000)^4000` is exact in the JSON report, and readable in the others.
pub fn elide_long_numbers(text: &str) -> std::borrow::Cow<'_, str> {
    let bytes = text.as_bytes();
    let mut run = 0usize;
    let long = bytes.iter().any(|b| {
        run = if b.is_ascii_digit() { run + 1 } else { 0 };
        run > MAX_SHOWN_DIGITS
    });
    if !long {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len().min(1 << 16));
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            // ASCII digits: every index here is a character boundary.
            let digits = &text[start..i];
            if digits.len() > MAX_SHOWN_DIGITS {
                let n = digits.len();
                out.push_str(&digits[..4]);
                out.push('…');
                out.push_str(&digits[n - 4..]);
                out.push_str(&format!(" ({n} digits)"));
            } else {
                out.push_str(digits);
            }
        } else {
            // Up to the next digit (a character boundary, since digits are ASCII).
            let start = i;
            while i < bytes.len() && !bytes[i].is_ascii_digit() {
                i += 1;
            }
            out.push_str(&text[start..i]);
        }
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_digit_runs_are_elided_and_short_ones_kept() {
        let long = "9".repeat(3011);
        let s = format!("lhs - rhs = ({long} - 1)/2, θ = 12°");
        assert_eq!(
            elide_long_numbers(&s),
            "lhs - rhs = (9999…9999 (3011 digits) - 1)/2, θ = 12°"
        );
        let edge = "1".repeat(MAX_SHOWN_DIGITS);
        assert_eq!(elide_long_numbers(&edge), edge);
        let over = format!("1234{}5678", "0".repeat(MAX_SHOWN_DIGITS - 7));
        assert_eq!(elide_long_numbers(&over), "1234…5678 (41 digits)");
        assert_eq!(elide_long_numbers("√2/2 - 1/3"), "√2/2 - 1/3");
    }
}
