#![doc = include_str!("../README.md")]

pub mod export;

pub use batwing_rig_hil::{LIB_NAME, MODEL_IDENTIFIER, PACKAGE};

#[cfg(test)]
mod tests {
    #[test]
    fn the_packer_names_this_package_and_library() {
        assert_eq!(super::PACKAGE, env!("CARGO_PKG_NAME"));
        assert_eq!(super::LIB_NAME, env!("CARGO_CRATE_NAME"));
    }
}
