//! The letters of the language: the characters a name is made of, and each one's form in LaTeX
//! math mode.
//!
//! The lexer reads a name with [`is_letter`] and nothing else, and every handout writer that
//! sets a letter in LaTeX (the `.tex` document, the `$…$` math of the Markdown) takes its form
//! from [`latex`]; so a letter the lexer accepts has a LaTeX form by construction, and the
//! tests go through every character there is to keep it so.
//!
//! The letters are the Latin `a`–`z`, `A`–`Z` and the Greek letters of [`GREEK`]: the 24
//! lower-case letters with the final sigma `ς` and without `π` (which is the number π), the 24
//! capitals, and the variant forms `ϑ ϕ ϖ ϱ ϵ ϰ`. LaTeX has no command for the capitals that
//! look like Latin ones, nor for `ο`: they are the Latin letters, the capitals upright like
//! LaTeX's other Greek capitals (`Α` is `\mathrm{A}`, `Ο` is `\mathrm{O}`, `ο` is `o`).

/// Every Greek letter the language accepts, with its LaTeX math-mode form (`ϰ`'s `\varkappa`
/// is from `amssymb`, which the handout's preamble loads).
pub const GREEK: [(char, &str); 54] = [
    ('α', "\\alpha"),
    ('β', "\\beta"),
    ('γ', "\\gamma"),
    ('δ', "\\delta"),
    ('ε', "\\varepsilon"),
    ('ζ', "\\zeta"),
    ('η', "\\eta"),
    ('θ', "\\theta"),
    ('ι', "\\iota"),
    ('κ', "\\kappa"),
    ('λ', "\\lambda"),
    ('μ', "\\mu"),
    ('ν', "\\nu"),
    ('ξ', "\\xi"),
    ('ο', "o"),
    ('ρ', "\\rho"),
    ('ς', "\\varsigma"),
    ('σ', "\\sigma"),
    ('τ', "\\tau"),
    ('υ', "\\upsilon"),
    ('φ', "\\varphi"),
    ('χ', "\\chi"),
    ('ψ', "\\psi"),
    ('ω', "\\omega"),
    ('Α', "\\mathrm{A}"),
    ('Β', "\\mathrm{B}"),
    ('Γ', "\\Gamma"),
    ('Δ', "\\Delta"),
    ('Ε', "\\mathrm{E}"),
    ('Ζ', "\\mathrm{Z}"),
    ('Η', "\\mathrm{H}"),
    ('Θ', "\\Theta"),
    ('Ι', "\\mathrm{I}"),
    ('Κ', "\\mathrm{K}"),
    ('Λ', "\\Lambda"),
    ('Μ', "\\mathrm{M}"),
    ('Ν', "\\mathrm{N}"),
    ('Ξ', "\\Xi"),
    ('Ο', "\\mathrm{O}"),
    ('Π', "\\Pi"),
    ('Ρ', "\\mathrm{P}"),
    ('Σ', "\\Sigma"),
    ('Τ', "\\mathrm{T}"),
    ('Υ', "\\Upsilon"),
    ('Φ', "\\Phi"),
    ('Χ', "\\mathrm{X}"),
    ('Ψ', "\\Psi"),
    ('Ω', "\\Omega"),
    ('ϑ', "\\vartheta"),
    ('ϕ', "\\phi"),
    ('ϖ', "\\varpi"),
    ('ϱ', "\\varrho"),
    ('ϵ', "\\epsilon"),
    ('ϰ', "\\varkappa"),
];

/// The LaTeX commands that read as another letter than the one [`GREEK`] writes with them:
/// `\phi` and `\epsilon` are `φ` and `ε` in the language (as `phi` is `φ`), as are `\varphi`
/// and `\varepsilon`.
const READ_AS: [(&str, char); 2] = [("phi", 'φ'), ("epsilon", 'ε')];

/// Whether `c` is a letter of the language: `a`–`z`, `A`–`Z` or a letter of [`GREEK`].
pub fn is_letter(c: char) -> bool {
    c.is_ascii_alphabetic() || greek(c).is_some()
}

/// The LaTeX math-mode form of a Greek letter of the language.
fn greek(c: char) -> Option<&'static str> {
    GREEK.iter().find(|(g, _)| *g == c).map(|(_, tex)| *tex)
}

/// The LaTeX math-mode form of a letter of the language (a Latin letter is itself); `None`
/// for any other character.
pub fn latex(c: char) -> Option<&'static str> {
    if c.is_ascii_alphabetic() {
        // Every ASCII letter, as a `&'static str`.
        const ASCII: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
        let i = ASCII.find(c)?;
        return ASCII.get(i..i + 1);
    }
    greek(c)
}

/// Every letter of the language, Latin then Greek.
pub fn letters() -> impl Iterator<Item = char> {
    ('A'..='Z')
        .chain('a'..='z')
        .chain(GREEK.iter().map(|(c, _)| *c))
}

/// The Greek letter a LaTeX command names (`theta` → `θ`, `vartheta` → `ϑ`, `Gamma` → `Γ`;
/// `phi` → `φ`), so that math typeset for LaTeX reads.
pub fn from_latex(cmd: &str) -> Option<char> {
    if let Some((_, c)) = READ_AS.iter().find(|(name, _)| *name == cmd) {
        return Some(*c);
    }
    GREEK
        .iter()
        .find(|(_, tex)| tex.strip_prefix('\\') == Some(cmd))
        .map(|(c, _)| *c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_letter_has_one_entry_and_a_latex_form_of_ascii() {
        let all: Vec<char> = letters().collect();
        assert_eq!(all.len(), 52 + GREEK.len());
        for (k, c) in all.iter().enumerate() {
            assert!(!all[..k].contains(c), "{c} twice");
            let tex = latex(*c).unwrap_or_else(|| panic!("{c} has no LaTeX form"));
            assert!(
                tex.is_ascii() && !tex.is_empty() && !tex.contains('?'),
                "{c}: {tex}"
            );
        }
        assert!(!is_letter('π') && latex('π').is_none());
        assert_eq!(latex('q'), Some("q"));
        assert_eq!(latex('ϑ'), Some("\\vartheta"));
    }

    #[test]
    fn latex_commands_read_back_as_their_letters() {
        for (c, tex) in GREEK {
            let Some(cmd) = tex.strip_prefix('\\') else {
                continue;
            };
            if cmd.starts_with("mathrm") {
                continue;
            }
            let expect = match c {
                'ϕ' => 'φ',
                'ϵ' => 'ε',
                c => c,
            };
            assert_eq!(from_latex(cmd), Some(expect), "\\{cmd}");
        }
        assert_eq!(from_latex("varphi"), Some('φ'));
        assert_eq!(from_latex("varepsilon"), Some('ε'));
        assert_eq!(from_latex("pi"), None);
        assert_eq!(from_latex("mathrm"), None);
    }
}
