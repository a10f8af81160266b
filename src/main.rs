fn main() {
    std::process::exit(mesoshock::cli::main());
}
