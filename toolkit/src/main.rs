//! The `elsync` command line: parses arguments, calls the library, formats results.
fn main() {
    println!("elsync");
}
