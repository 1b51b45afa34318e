//! Numbers for vector files: hundredths of a pixel written as short decimals.

use std::fmt::Write;

/// Appends `hundredths / 100` with no trailing zeros: `12345` as `123.45`, `1200` as
/// `12`, `-5` as `-0.05`.
pub fn push_hundredths(out: &mut String, hundredths: i64) {
    if hundredths < 0 {
        out.push('-');
    }
    let magnitude = hundredths.unsigned_abs();
    let (whole, fraction) = (magnitude / 100, magnitude % 100);
    // Writing to a String cannot fail.
    let _ = write!(out, "{whole}");
    match fraction {
        0 => {}
        f if f % 10 == 0 => {
            let _ = write!(out, ".{}", f / 10);
        }
        f => {
            let _ = write!(out, ".{f:02}");
        }
    }
}

/// Appends a pair of coordinates as path data: a separator is needed before a number
/// only where it does not start with a minus sign.
pub fn push_pair(out: &mut String, (x, y): (i64, i64), after_number: bool) {
    if after_number && x >= 0 {
        out.push(' ');
    }
    push_hundredths(out, x);
    if y >= 0 {
        out.push(' ');
    }
    push_hundredths(out, y);
}

/// An 8-bit colour as `#rrggbb`, or `#rgb` where each channel's two digits are the same.
#[must_use]
pub fn hex_colour([r, g, b]: [u8; 3]) -> String {
    if [r, g, b].iter().all(|c| c >> 4 == c & 15) {
        format!("#{:x}{:x}{:x}", r & 15, g & 15, b & 15)
    } else {
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hundredths(v: i64) -> String {
        let mut s = String::new();
        push_hundredths(&mut s, v);
        s
    }

    #[test]
    fn hundredths_are_written_short_and_exact() {
        assert_eq!(hundredths(12345), "123.45");
        assert_eq!(hundredths(1200), "12");
        assert_eq!(hundredths(1230), "12.3");
        assert_eq!(hundredths(-5), "-0.05");
        assert_eq!(hundredths(0), "0");
        assert_eq!(hundredths(-100), "-1");
    }

    #[test]
    fn pairs_need_a_space_only_before_a_positive_number() {
        let mut s = String::from("l");
        push_pair(&mut s, (150, -250), false);
        push_pair(&mut s, (-100, 300), true);
        push_pair(&mut s, (100, 0), true);
        assert_eq!(s, "l1.5-2.5-1 3 1 0");
    }

    #[test]
    fn colours_shorten_where_they_can() {
        assert_eq!(hex_colour([255, 255, 255]), "#fff");
        assert_eq!(hex_colour([0x11, 0x22, 0x33]), "#123");
        assert_eq!(hex_colour([0x10, 0x22, 0x33]), "#102233");
    }
}
