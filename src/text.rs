//! Numbers as text, in one place: each function says what it rounds to. Running text
//! (reports, descriptions, captions, messages), table cells and tick labels; CSV cells are
//! `report::csv_number` (the shortest round-trip form).

/// 4 significant digits, trailing zeros dropped (0.11, 2.5, 500, 307.9): a number in
/// running text.
pub fn four_significant(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    significant(v, 4)
}

/// 12 significant digits, trailing zeros dropped: a number in a message where its digits
/// matter, so that sums of decimal fractions print as written (0.2 + 0.5 + 0.4 → 1.1, not
/// 1.0999999999999999) while a small miss still shows (1.0000001).
pub fn twelve_significant(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    significant(v, 12)
}

/// [`four_significant`] by its former name (running text).
pub use four_significant as text_number;
/// [`twelve_significant`] by its former name (messages).
pub use twelve_significant as short_number;

#[cfg(feature = "cli")]
/// 6 significant digits with the trailing zeros kept (`0.500000`, `307.940`), in exponent
/// form (`1.23457e7`) outside 1e-3 ≤ |v| < 1e6; −0 prints as 0: a table cell.
pub fn six_significant_fixed(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    // (−0, e.g. a damping ratio of a mode the loop leaves undamped, prints as 0.)
    let value = if value == 0.0 { 0.0 } else { value };
    let a = value.abs();
    if a == 0.0 || (1e-3..1e6).contains(&a) {
        let digits = if a == 0.0 {
            5
        } else {
            (5 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{value:.digits$}")
    } else {
        format!("{value:.5e}")
    }
}

#[cfg(feature = "cli")]
/// 3 decimals, trailing zeros dropped, for 1e-2 ≤ |v| < 1e4 (`0.25`, `1500`); else one
/// decimal in exponent form (`2.5e-3`): a tick label.
pub(crate) fn three_decimals_tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        trim_zeros(format!("{v:.3}"))
    } else {
        format!("{v:.1e}")
    }
}

/// `v` (finite, non-zero) to `digits` significant digits, trailing zeros dropped.
fn significant(v: f64, digits: i32) -> String {
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    trim_zeros(format!("{v:.decimals$}"))
}

/// A decimal without its trailing zeros (and point): `2.500` → `2.5`, `500.0` → `500`.
fn trim_zeros(s: String) -> String {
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
        assert_eq!(four_significant(307.94), "307.9");
        assert_eq!(four_significant(0.11), "0.11");
        assert_eq!(twelve_significant(0.2 + 0.5 + 0.4), "1.1");
        assert_eq!(twelve_significant(1.0000001), "1.0000001");
        assert_eq!(twelve_significant(2.5e-7), "0.00000025");
    }

    #[cfg(feature = "cli")]
    #[test]
    fn table_cells_and_ticks() {
        assert_eq!(six_significant_fixed(-0.0), "0.00000");
        assert_eq!(six_significant_fixed(307.94), "307.940");
        assert_eq!(six_significant_fixed(1.5e7), "1.50000e7");
        assert_eq!(three_decimals_tick(1500.0), "1500");
        assert_eq!(three_decimals_tick(0.125), "0.125");
        assert_eq!(three_decimals_tick(2.5e-3), "2.5e-3");
    }
}
