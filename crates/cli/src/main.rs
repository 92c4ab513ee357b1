//! The `trisearch` binary.

fn main() {
    eprintln!("trisearch: not built yet");
    std::process::exit(2);
}
