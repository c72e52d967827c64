//! The `agv` binary: parses the command line and hands over to the library.

fn main() -> std::process::ExitCode {
    agv_supervisor::cli::run()
}
