//! Placeholder replaced by the latency benchmark in the next commit.
fn main() {}
