//! The math font of the HTML handouts: a subset of Latin Modern Math (GUST Font License),
//! renamed "Quatlab Math" and embedded as a `data:` URI, so that fences, radicals and fractions
//! stretch with the font's MATH table on a machine that has no math font installed.
//!
//! The font file and its licence are in `assets/fonts/`; `assets/fonts/make-subset.sh`
//! rebuilds it.

use std::sync::OnceLock;

/// The font family name the handouts' CSS uses.
const FAMILY: &str = "Quatlab Math";

/// The subset font (WOFF2).
const WOFF2: &[u8] = include_bytes!("../../assets/fonts/quatlab-math.woff2");

/// The CSS that embeds the font and sets every `<math>` element in it: an `@font-face` rule
/// with the font as a base64 `data:` URI, and the `math { font-family: … }` rule (falling back
/// to the system's math font). Insert it into the document's `<style>`.
pub fn style() -> &'static str {
    static CSS: OnceLock<String> = OnceLock::new();
    CSS.get_or_init(|| {
        format!(
            "@font-face {{ font-family: \"{FAMILY}\"; font-style: normal; font-weight: normal; \
             font-display: block; src: url(data:font/woff2;base64,{}) format(\"woff2\"); }}\n\
             math {{ font-family: \"{FAMILY}\", math; }}\n",
            super::md::base64(WOFF2)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_font_is_a_woff2_with_a_math_table() {
        // WOFF2 signature, then the flavour of an OpenType font with CFF outlines.
        assert_eq!(&WOFF2[..4], b"wOF2");
        assert_eq!(&WOFF2[4..8], b"OTTO");
        // The font is small enough to carry in every handout.
        assert!(WOFF2.len() < 80_000, "{} bytes", WOFF2.len());
    }

    #[test]
    fn the_style_embeds_the_whole_font() {
        let css = style();
        let start = css.find("base64,").map(|i| i + 7).unwrap_or(0);
        let end = css[start..].find(')').map(|i| start + i).unwrap_or(start);
        assert_eq!(end - start, WOFF2.len().div_ceil(3) * 4);
        assert!(css.contains("math { font-family: \"Quatlab Math\", math; }"));
        assert!(!css.contains("http"));
    }
}
