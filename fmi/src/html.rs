//! What the FMUs' documentation pages share: one escape for text in HTML.

/// `s` with `&`, `<` and `>` escaped, for text between HTML tags.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
