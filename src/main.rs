//! The `eyrie` binary: parse the command line and run the verb.

fn main() -> std::process::ExitCode {
    eyrie::cli::main()
}
