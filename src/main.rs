//! The `bspaint` command line: thin wrappers over the library, one module per subcommand.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
