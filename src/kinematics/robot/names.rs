//! Joint names as every export writes them: a name goes raw into the CSV header
//! (`<joint>_pos`) and into URScript comments, so a name that could break a column or be read
//! by a spreadsheet as a formula is refused where the arm is given (request or registration).

/// Longest joint name (characters).
pub const MAX_JOINT_NAME: usize = 64;

/// Characters that may not start a name: a spreadsheet reads `=`, `+`, `-`, `@` as a formula.
pub const FORMULA_PREFIXES: [char; 4] = ['=', '+', '-', '@'];

/// Why `name` cannot be a joint name, or `Ok`: 1 to [`MAX_JOINT_NAME`] characters, no control
/// character, no comma, no quote (`"` or `'`), not starting with a [`FORMULA_PREFIXES`] one.
pub fn check_joint_name(name: &str) -> Result<(), String> {
    let n = name.chars().count();
    if n == 0 || n > MAX_JOINT_NAME {
        return Err(format!("a joint name must be 1 to {MAX_JOINT_NAME} characters, got {n}"));
    }
    if let Some(c) = name.chars().find(|c| c.is_control() || matches!(c, ',' | '"' | '\'')) {
        return Err(format!("a joint name may not hold {c:?} (control characters, commas and quotes break CSV)"));
    }
    if name.starts_with(FORMULA_PREFIXES) {
        return Err("a joint name may not start with `=`, `+`, `-` or `@` (a spreadsheet formula)".to_owned());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_would_break_a_csv_column_or_run_as_a_formula_are_refused() {
        for ok in ["shoulder_pan_joint", "wrist_3_link-tool0_fixed_joint", "J1", "a=b"] {
            assert_eq!(check_joint_name(ok), Ok(()), "{ok}");
        }
        for bad in ["", "a,b", "a\nb", "a\"b", "it's", "=HYPERLINK(1)", "+1", "-x", "@SUM(A1)", &"j".repeat(65)] {
            assert!(check_joint_name(bad).is_err(), "{bad:?}");
        }
    }
}
