//! Error text as sent: a client's huge input is never echoed back in full. Every word (a run
//! without whitespace: a quoted name, a number) longer than 100 characters is cut to 100 plus
//! `…`, and the whole text to 1,000 characters plus `…`.

use serde::Serializer;

/// The longest word kept whole (characters).
pub const MAX_WORD_CHARS: usize = 100;
/// The longest text kept whole (characters).
pub const MAX_TEXT_CHARS: usize = 1_000;

/// `text` with long words and a long tail cut.
pub fn bounded(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(MAX_TEXT_CHARS + 8));
    let mut word = 0;
    let mut total = 0;
    for c in text.chars() {
        word = if c.is_whitespace() { 0 } else { word + 1 };
        if word > MAX_WORD_CHARS {
            if word == MAX_WORD_CHARS + 1 {
                out.push('…');
            }
            continue;
        }
        if total == MAX_TEXT_CHARS {
            out.push('…');
            break;
        }
        out.push(c);
        total += 1;
    }
    out
}

/// Serialises a string through [`bounded`].
pub fn serialize<S: Serializer>(text: &str, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(&bounded(text))
}

/// Serialises an optional string through [`bounded`].
pub fn serialize_option<S: Serializer>(text: &Option<String>, serializer: S) -> Result<S::Ok, S::Error> {
    match text {
        Some(t) => serializer.serialize_some(&bounded(t)),
        None => serializer.serialize_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_is_unchanged_and_long_words_and_tails_are_cut() {
        assert_eq!(bounded("unknown scenario `paper/one`"), "unknown scenario `paper/one`");
        let name = "x".repeat(1_000_000);
        let cut = bounded(&format!("unknown scenario `{name}` here"));
        assert_eq!(cut, format!("unknown scenario `{}… here", "x".repeat(99)));
        let many = "word ".repeat(1_000);
        assert_eq!(bounded(&many).chars().count(), MAX_TEXT_CHARS + 1);
    }
}
