//! How values appear in messages: numbers in a few characters.

/// A number in at most a dozen characters or so: as Rust writes it when that is short, else in
/// exponent form with the shortest digits that read back the same (`1e300`, not 301 digits).
pub fn short_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_stay_short() {
        assert_eq!(short_number(1e300), "1e300");
        assert_eq!(short_number(2.5), "2.5");
        assert_eq!(short_number(-1.5e-30), "-1.5e-30");
        assert_eq!(short_number(f64::NAN), "NaN");
    }
}
