//! Numbers as a person reads them in messages and reports.

/// `x` with the shortest digits that read back as `x`, in scientific notation
/// when it is very small or very large: `1e-9`, not `0.000000001`.
pub fn plain(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A fraction `u` as a percentage with the fewest decimals (at least one) that
/// read back as `u`: 0.2 is "20.0", but 0.19999999999999998 is
/// "19.999999999999998", so a value just below a threshold is not shown on it.
pub fn percent(u: f64) -> String {
    if !u.is_finite() {
        return format!("{u}");
    }
    // Judged in decimal (`…e-2` read back), since u × 100 may round onto the threshold.
    let p = u * 100.0;
    (1..=17)
        .map(|d| format!("{p:.d$}"))
        .find(|s| format!("{s}e-2").parse::<f64>() == Ok(u))
        .unwrap_or_else(|| times_100(&format!("{u}")))
}

/// A decimal's text × 100, by moving its point: exact, unlike a product of doubles.
fn times_100(decimal: &str) -> String {
    let (sign, digits) = match decimal.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", decimal),
    };
    let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
    let frac = format!("{frac:0<2}");
    let whole = format!("{int}{}", &frac[..2]);
    let whole = whole.trim_start_matches('0');
    let rest = if frac.len() > 2 { &frac[2..] } else { "0" };
    format!(
        "{sign}{}.{rest}",
        if whole.is_empty() { "0" } else { whole }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_numbers_are_scientific() {
        assert_eq!(plain(1e-9), "1e-9");
        assert_eq!(plain(0.001), "0.001");
        assert_eq!(plain(-0.001), "-0.001");
        assert_eq!(plain(2.5e8), "2.5e8");
        assert_eq!(plain(0.0), "0");
    }

    #[test]
    fn a_percentage_never_rounds_onto_a_threshold() {
        assert_eq!(percent(0.2), "20.0");
        assert_eq!(percent(0.15), "15.0");
        assert_eq!(percent(0.025), "2.5");
        let below = 0.19999999999999998;
        assert!(below < 0.2);
        let shown = percent(below);
        assert_ne!(shown, "20.0");
        assert_eq!(shown, "19.999999999999998");
        assert_eq!(times_100("0.005"), "0.5");
        assert_eq!(times_100("-1.5"), "-150.0");
    }
}
