//! Feature unification for the BatWing workspace (the workspace-hack pattern of
//! cargo-hakari): no code, only dependencies with the features the test build turns on, so
//! that `cargo build` and `cargo test` compile each dependency once. See Cargo.toml.
