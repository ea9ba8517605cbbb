//! Numbers as `check` prints them: short, signed only when non-zero, never a
//! long row of digits (a condition number of 10²⁷ is `8.376e27`,
//! a residual of −0 is `0`).

/// Six significant digits without trailing zeros for 10⁻³ ≤ |v| < 10⁶,
/// else four in exponent form; `0` for ±0, `inf`/`nan` as such. At most
/// 11 characters.
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    if !(1e-3..1e6).contains(&v.abs()) {
        return format!("{v:.3e}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `[a, b, c]` with each number [`short`].
pub fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| short(x)).collect();
    format!("[{}]", items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers_are_short_and_unsigned_at_zero() {
        let cases = [
            (-0.0, "0"),
            (0.0, "0"),
            (8.376229200292635e27, "8.376e27"),
            (2.512659101387011e-28, "2.513e-28"),
            (2.1046608535418936, "2.10466"),
            (-0.00123456789, "-0.00123457"),
            (999_999.4, "999999"),
            (1.0, "1"),
            (f64::INFINITY, "inf"),
        ];
        for (v, text) in cases {
            assert_eq!(short(v), text, "{v:e}");
        }
        for e in -300..300 {
            for m in [-9.87654321, 1.0, 5.5] {
                let s = short(m * 10f64.powi(e));
                assert!(s.len() <= 12, "{s}");
                let back: f64 = s.parse().unwrap();
                assert!((back / (m * 10f64.powi(e)) - 1.0).abs() < 1e-3, "{s}");
            }
        }
    }
}
