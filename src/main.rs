fn main() {
    if let Err(e) = fibernet::cli::main() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
