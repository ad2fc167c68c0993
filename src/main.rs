//! `valve-designer`: the window, or a command (see `valve-designer --help`).

use std::process::ExitCode;

fn main() -> ExitCode {
    valve_designer::cli::main()
}
