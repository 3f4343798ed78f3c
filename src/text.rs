//! Numbers in running text (reports, descriptions, captions).

/// A number in running text: 4 significant digits, trailing zeros dropped (0.11, 2.5, 500,
/// 307.9).
pub fn text_number(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}
