//! Where a key sits in a JSON text. serde reads a tagged object (a material with its `model`) whole before
//! it looks at its fields, so its "unknown field" error carries the position of the object's closing
//! brace; the user needs the position of the key itself, found here by walking the text.

/// One open object or array on the way down to the current token.
enum Open {
    /// An object: the key last read, and whether the next string is a key.
    Object {
        key: Option<String>,
        expect_key: bool,
    },
    /// An array: the index of the current element.
    Array { index: usize },
}

/// The JSON path of the innermost open container, written as serde_path_to_error writes it
/// (`parts[0].material`, `.` for the root).
fn path_of(stack: &[Open]) -> String {
    let mut out = String::new();
    for open in &stack[..stack.len().saturating_sub(1)] {
        match open {
            Open::Object { key, .. } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key.as_deref().unwrap_or("?"));
            }
            Open::Array { index } => out.push_str(&format!("[{index}]")),
        }
    }
    if out.is_empty() {
        ".".into()
    } else {
        out
    }
}

/// The line and column (both from 1, columns in bytes as serde_json counts them) of the key `key` of
/// the object at `json_path`, if the text has one.
pub fn key_position(text: &str, json_path: &str, key: &str) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut stack: Vec<Open> = Vec::new();
    let (mut line, mut line_start) = (1usize, 0usize);
    let mut k = 0;
    while k < bytes.len() {
        match bytes[k] {
            b'\n' => {
                line += 1;
                line_start = k + 1;
            }
            b'{' => stack.push(Open::Object {
                key: None,
                expect_key: true,
            }),
            b'[' => stack.push(Open::Array { index: 0 }),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Open::Object { expect_key, .. }) => *expect_key = true,
                Some(Open::Array { index }) => *index += 1,
                None => {}
            },
            b'"' => {
                let start = k;
                let end = string_end(bytes, k)?;
                if let Some(Open::Object {
                    key: current,
                    expect_key: expect @ true,
                }) = stack.last_mut()
                {
                    let name = text.get(start + 1..end)?;
                    *current = Some(name.to_string());
                    *expect = false;
                    if name == key && path_of(&stack) == json_path {
                        return Some((line, start - line_start + 1));
                    }
                }
                k = end;
            }
            _ => {}
        }
        k += 1;
    }
    None
}

/// The index of the quote that closes the string opened at `open`.
fn string_end(bytes: &[u8], open: usize) -> Option<usize> {
    let mut k = open + 1;
    while k < bytes.len() {
        match bytes[k] {
            b'\\' => k += 2,
            b'"' => return Some(k),
            _ => k += 1,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_key_of_the_object_at_the_path() {
        let text = "{\n  \"parts\": [\n    { \"material\": { \"ro\": 1 } },\n    { \"material\": {\n      \"model\": \"null\", \"ro\": 1, \"youngs\": 3 } }\n  ]\n}\n";
        assert_eq!(
            key_position(text, "parts[1].material", "youngs"),
            Some((5, 33))
        );
        assert_eq!(key_position(text, "parts[0].material", "ro"), Some((3, 21)));
        assert_eq!(key_position(text, "parts[0].material", "youngs"), None);
        assert_eq!(key_position(text, ".", "parts"), Some((2, 3)));
    }

    #[test]
    fn strings_with_quotes_and_braces_do_not_confuse_it() {
        let text = r#"{ "title": "a \"{[\" b", "control": { "x": 1 } }"#;
        assert_eq!(key_position(text, "control", "x"), Some((1, 39)));
    }
}
