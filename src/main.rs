use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = kinema::cli::Cli::parse();
    match kinema::cli::run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("kinema: error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
