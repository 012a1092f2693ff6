//! Where the value of a top-level key lies in a JSON text, so that an error inside a part
//! parsed again on its own (a sweep spec's `base`) is reported at its line and column in the
//! file. The text is known to be valid JSON (it was parsed first); anything else gives `None`.

use std::ops::Range;

/// The byte range of the value of `key` in the top-level object of `text`.
#[must_use]
pub fn top_level_value(text: &str, key: &str) -> Option<Range<usize>> {
    let b = text.as_bytes();
    let mut i = skip_ws(b, 0);
    if b.get(i) != Some(&b'{') {
        return None;
    }
    i += 1;
    loop {
        i = skip_ws(b, i);
        let key_end = skip_string(b, i)?;
        let name: String = serde_json::from_str(&text[i..key_end]).ok()?;
        i = skip_ws(b, key_end);
        if b.get(i) != Some(&b':') {
            return None;
        }
        i = skip_ws(b, i + 1);
        let value_end = skip_value(b, i)?;
        if name == key {
            return Some(i..value_end);
        }
        i = skip_ws(b, value_end);
        match b.get(i) {
            Some(b',') => i += 1,
            _ => return None,
        }
    }
}

/// The 1-based (line, column) of byte `offset`, columns in bytes as serde_json counts them.
#[must_use]
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|&&c| c == b'\n').count() + 1;
    let start = before
        .iter()
        .rposition(|&c| c == b'\n')
        .map_or(0, |p| p + 1);
    (line, offset - start + 1)
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while b.get(i).is_some_and(u8::is_ascii_whitespace) {
        i += 1;
    }
    i
}

/// The end (after the closing quote) of the string starting at `i`.
fn skip_string(b: &[u8], i: usize) -> Option<usize> {
    if b.get(i) != Some(&b'"') {
        return None;
    }
    let mut j = i + 1;
    loop {
        match b.get(j)? {
            b'\\' => j += 2,
            b'"' => return Some(j + 1),
            _ => j += 1,
        }
    }
}

fn skip_value(b: &[u8], i: usize) -> Option<usize> {
    match b.get(i)? {
        b'"' => skip_string(b, i),
        b'{' | b'[' => {
            let (mut depth, mut j) = (0_usize, i);
            loop {
                match b.get(j)? {
                    b'"' => {
                        j = skip_string(b, j)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
        }
        _ => {
            let mut j = i;
            while b
                .get(j)
                .is_some_and(|c| !matches!(c, b',' | b'}' | b']') && !c.is_ascii_whitespace())
            {
                j += 1;
            }
            Some(j)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_value_past_strings_with_brackets_and_escapes() {
        let text = "{\"a\": \"x}\\\"]\", \"n\": -1.5e3,\n \"base\": {\"b\": [1, \"]\"]}, \"z\": 1}";
        let r = top_level_value(text, "base").unwrap();
        assert_eq!(&text[r.clone()], "{\"b\": [1, \"]\"]}");
        assert_eq!(line_column(text, r.start), (2, 10));
        assert_eq!(&text[top_level_value(text, "n").unwrap()], "-1.5e3");
        assert_eq!(top_level_value(text, "missing"), None);
        assert_eq!(top_level_value("[1]", "base"), None);
    }
}
