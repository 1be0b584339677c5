//! The lexer: bytes of a scene file → tokens with line and column.
//!
//! Rules (scene-format.md, "Lexical rules"): white space (space, tab, CR,
//! LF, FF, VT) separates tokens; `{` and `}` are tokens of their own even
//! when glued to a word; `!` starts a comment to the end of the line, also in
//! the middle of a word, and ends that word; the last token counts without a
//! trailing newline. Bytes are not decoded: a file need not be UTF-8 (a
//! token's text is converted lossily, comments are never looked at).
//! Lines and columns count from 1; a column counts bytes, as glref does.
//! Each token also carries its byte span in the source, so a tool that
//! edits scene text (`tiler compare`) replaces exactly the words the
//! reader reads.

use std::ops::Range;

/// One word of the scene with where it starts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    pub text: String,
    pub line: u32,
    pub col: u32,
    /// The token's bytes in the source: `source[span]` is its text.
    pub span: Range<usize>,
}

impl Token {
    /// The token's width in characters as shown (at least 1), for carets:
    /// a byte that is not UTF-8 shows as one U+FFFD.
    pub fn width(&self) -> u32 {
        (self.text.chars().count().min(u32::MAX as usize) as u32).max(1)
    }
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | 0x0c | 0x0b)
}

/// Splits `source` into tokens.
pub fn tokenize(source: &[u8]) -> Vec<Token> {
    tokenize_at_most(source, u64::MAX)
}

/// Splits `source` into tokens, stopping after `max` + 1 of them (so that a
/// caller can tell that there were more than `max`).
pub fn tokenize_at_most(source: &[u8], max: u64) -> Vec<Token> {
    let mut tokens = Vec::new();
    let (mut line, mut col) = (1u32, 1u32);
    let mut i = 0;
    while i < source.len() {
        let b = source[i];
        if b == b'\n' {
            line += 1;
            col = 1;
            i += 1;
        } else if is_space(b) {
            col += 1;
            i += 1;
        } else if b == b'!' {
            while i < source.len() && source[i] != b'\n' {
                i += 1;
            }
        } else {
            let start = i;
            if b == b'{' || b == b'}' {
                i += 1;
            } else {
                while i < source.len() {
                    let c = source[i];
                    if is_space(c) || c == b'!' || c == b'{' || c == b'}' {
                        break;
                    }
                    i += 1;
                }
            }
            if tokens.len() as u64 > max {
                break;
            }
            tokens.push(Token {
                text: String::from_utf8_lossy(&source[start..i]).into_owned(),
                line,
                col,
                span: start..i,
            });
            col += (i - start) as u32;
        }
    }
    tokens
}

/// The text of line `line` (1-based) of `source`, without its line end,
/// lossily decoded; None past the end.
pub fn source_line(source: &[u8], line: u32) -> Option<String> {
    let text = source
        .split(|&b| b == b'\n')
        .nth(line.checked_sub(1)? as usize)?;
    let text = text.strip_suffix(b"\r").unwrap_or(text);
    Some(String::from_utf8_lossy(text).into_owned())
}

/// Hill's numbers: decimal, optional sign, digits with an optional point
/// (`.8`, `-3`, `2.`), optional exponent (`1e-3`). None when `text` is not
/// one; the value may be infinite when the exponent is too large (the
/// caller rejects it).
pub fn parse_number(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let mut digits = 0;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
        digits += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
            digits += 1;
        }
    }
    if digits == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == start {
            return None;
        }
    }
    if i != b.len() {
        return None;
    }
    text.parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &[u8]) -> Vec<String> {
        tokenize(s).into_iter().map(|t| t.text).collect()
    }

    #[test]
    fn braces_split_glued_words() {
        assert_eq!(
            words(b"jackPart{ a}def b{}"),
            ["jackPart", "{", "a", "}", "def", "b", "{", "}"]
        );
    }

    #[test]
    fn bang_ends_a_word_and_runs_to_the_end_of_line() {
        assert_eq!(words(b"sphere!no space\npop"), ["sphere", "pop"]);
        assert_eq!(words(b"! whole line\r\ncube ! trailing {\r\n"), ["cube"]);
    }

    #[test]
    fn last_token_without_newline_counts() {
        assert_eq!(
            words(b"scale 2 2 2 sphere"),
            ["scale", "2", "2", "2", "sphere"]
        );
    }

    #[test]
    fn all_white_space_separates() {
        assert_eq!(
            words(b"a\tb\x0bc\x0cd\re\nf"),
            ["a", "b", "c", "d", "e", "f"]
        );
    }

    #[test]
    fn lines_and_columns_count_bytes_from_one() {
        let t = tokenize(b"! \x96 x\r\n  light 1\r\n\tcube{");
        let at: Vec<_> = t.iter().map(|t| (t.text.as_str(), t.line, t.col)).collect();
        assert_eq!(
            at,
            [("light", 2, 3), ("1", 2, 9), ("cube", 3, 2), ("{", 3, 6)]
        );
    }

    #[test]
    fn spans_are_the_bytes_of_each_word() {
        let src = b"! c {\n\tcube{x}  pop\r\n";
        let t = tokenize(src);
        let spans: Vec<_> = t.iter().map(|t| &src[t.span.clone()]).collect();
        assert_eq!(spans, [&b"cube"[..], b"{", b"x", b"}", b"pop"]);
        assert_eq!(t[0].span, 7..11);
    }

    #[test]
    fn non_utf8_bytes_in_words_are_kept_lossily() {
        let t = tokenize(b"ab\xffc");
        assert_eq!(t.len(), 1);
        assert_eq!(t[0].text, "ab\u{fffd}c");
    }

    #[test]
    fn numbers() {
        for (s, v) in [
            (".8", 0.8),
            ("-3", -3.0),
            ("2.", 2.0),
            ("1e-3", 1e-3),
            ("+4E2", 400.0),
        ] {
            assert_eq!(parse_number(s), Some(v), "{s}");
        }
        for s in [
            "", ".", "-", "e3", "1e", "1e+", "1.2.3", "0x10", "nan", "inf", "1,5", "3f",
        ] {
            assert_eq!(parse_number(s), None, "{s}");
        }
        assert_eq!(parse_number("1e999"), Some(f64::INFINITY));
    }

    #[test]
    fn source_lines() {
        let s = b"a\r\nb b\nc";
        assert_eq!(source_line(s, 2).as_deref(), Some("b b"));
        assert_eq!(source_line(s, 3).as_deref(), Some("c"));
        assert_eq!(source_line(s, 4), None);
        assert_eq!(source_line(s, 0), None);
    }
}
