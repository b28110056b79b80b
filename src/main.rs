//! The `vperf` binary: everything is in the library's [`vperf::main`].

fn main() -> std::process::ExitCode {
    vperf::main()
}
