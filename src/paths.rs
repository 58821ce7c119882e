//! What the commands read from a file's name.

use std::path::Path;

/// A file's extension in lower case (empty if none): what the commands dispatch on.
pub fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}
