//! Placeholder replaced by the pipeline benches.
fn main() {}
