//! Helpers shared by the binary's integration tests.

use std::process::{Command, Output};

/// Runs `roview` with `args`, logging warnings only.
pub fn roview(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roview"))
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("roview runs")
}
