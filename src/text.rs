//! Numbers in running text (reports, descriptions, captions).

/// A number in running text: 4 significant digits, trailing zeros dropped (0.11, 2.5, 500,
/// 307.9).
pub fn text_number(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    significant(v, 4)
}

/// A number in a message where its digits matter: 12 significant digits, trailing zeros
/// dropped, so that sums of decimal fractions print as written (0.2 + 0.5 + 0.4 → 1.1, not
/// 1.0999999999999999) while a small miss still shows (1.0000001).
pub fn short_number(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    significant(v, 12)
}

/// `v` (finite, non-zero) to `digits` significant digits, trailing zeros dropped.
fn significant(v: f64, digits: i32) -> String {
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_as_written() {
        assert_eq!(text_number(307.94), "307.9");
        assert_eq!(text_number(0.11), "0.11");
        assert_eq!(short_number(0.2 + 0.5 + 0.4), "1.1");
        assert_eq!(short_number(1.0000001), "1.0000001");
        assert_eq!(short_number(2.5e-7), "0.00000025");
    }
}
