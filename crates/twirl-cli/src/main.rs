//! The `twirl` command line.

fn main() {}
