//! The point-line format read by `proctex sample`: one point per line, `x y [z [t]]`.
//!
//! A line holds 2 to 4 numbers separated by whitespace; missing `z` and `t` are 0. Blank
//! (or all-whitespace) lines carry no point. Anything else is an error whose text quotes the
//! trimmed line; the CLI prefixes it with `stdin line N: `.

/// Parses one line of `proctex sample` input into a point `[x, y, z, t]`.
///
/// Returns `Ok(None)` for a blank line, `Ok(Some(point))` for 2 to 4 numbers (`z` and `t`
/// default to 0). Numbers are read as Rust `f32` literals, so `inf`, `NaN` and `1e40`
/// (which rounds to infinity) are accepted.
///
/// ```
/// use proctex::sample::parse_point_line;
/// assert_eq!(parse_point_line("0.25 0.5"), Ok(Some([0.25, 0.5, 0.0, 0.0])));
/// assert_eq!(parse_point_line("  1 2 3 4 "), Ok(Some([1.0, 2.0, 3.0, 4.0])));
/// assert_eq!(parse_point_line("   "), Ok(None));
/// assert_eq!(
///     parse_point_line("0.1 zebra"),
///     Err("expected 2 to 4 numbers (x y [z [t]]), found '0.1 zebra'".to_string())
/// );
/// ```
///
/// # Errors
/// A message naming the expected form and quoting the trimmed line when the line does not
/// hold 2 to 4 numbers.
pub fn parse_point_line(line: &str) -> Result<Option<[f32; 4]>, String> {
    let trimmed = line.trim();
    if trimmed.is_empty() {
        return Ok(None);
    }
    let bad = || format!("expected 2 to 4 numbers (x y [z [t]]), found '{trimmed}'");
    let mut p = [0.0f32; 4];
    let mut n = 0;
    for word in line.split_whitespace() {
        if n == 4 {
            return Err(bad());
        }
        p[n] = word.parse::<f32>().map_err(|_| bad())?;
        n += 1;
    }
    if n < 2 {
        return Err(bad());
    }
    Ok(Some(p))
}
