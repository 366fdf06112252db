//! `icecrush-impact`: see `icecrush-impact --help` and docs/scenario.md.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::install_panic_hook();
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", cli::one_line(&format!("{e:#}")));
            cli::exit_code(&e)
        }
    }
}
