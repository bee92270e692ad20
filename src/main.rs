//! The `prism` command line.
fn main() {
    println!("prism");
}
