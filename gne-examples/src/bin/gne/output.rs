//! Printing results: JSON for scripts, text for people.

use serde::Serialize;

/// An error a command reports before exiting non-zero.
pub type CliError = Box<dyn std::error::Error>;

/// Prints `value` as pretty JSON when `json` is set, else `text()`.
pub fn emit<T: Serialize>(
    json: bool,
    value: &T,
    text: impl FnOnce() -> String,
) -> Result<(), CliError> {
    if json {
        println!("{}", serde_json::to_string_pretty(value)?);
    } else {
        println!("{}", text());
    }
    Ok(())
}
