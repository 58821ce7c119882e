//! How a command fails: bad input (exit 2) or a failed run (exit 1).

use std::fmt;

/// Exit code for a run that failed after it started.
pub const RUN_FAILED: u8 = 1;
/// Exit code for input that cannot be run.
pub const BAD_INPUT: u8 = 2;

/// An error with the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    /// Process exit code.
    pub code: u8,
    /// What went wrong, with context.
    pub error: anyhow::Error,
}

impl fmt::Display for Failure {
    /// The error and its causes, each cause only if the text so far does not already say it (library
    /// errors put their source into their own message).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut text = String::new();
        for cause in self.error.chain() {
            let c = cause.to_string();
            if text.is_empty() {
                text = c;
            } else if !text.contains(&c) {
                text.push_str(": ");
                text.push_str(&c);
            }
        }
        f.write_str(&text)
    }
}

/// Bad input: exit 2.
pub fn bad_input(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: BAD_INPUT,
        error: error.into(),
    }
}

/// A run that failed: exit 1.
pub fn run_failed(error: impl Into<anyhow::Error>) -> Failure {
    Failure {
        code: RUN_FAILED,
        error: error.into(),
    }
}

/// Result of a command.
pub type CmdResult<T = ()> = Result<T, Failure>;

/// A pre-processor error: bad input, exit 2 (including "not supported yet").
pub fn input_error(e: sph_prepost::PrepostError) -> Failure {
    // a missing file in the words the other commands use, without the OS's error number
    if let sph_prepost::PrepostError::Io { path, source } = &e {
        if source.kind() == std::io::ErrorKind::NotFound {
            return bad_input(anyhow::anyhow!("{}: no such file", path.display()));
        }
    }
    bad_input(anyhow::anyhow!(e))
}
