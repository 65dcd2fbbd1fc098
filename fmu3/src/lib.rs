#![doc = include_str!("../README.md")]

pub mod export;

pub use batwing_fmu::arrays::{
    LIB_NAME_3 as LIB_NAME, MODEL_IDENTIFIER_3 as MODEL_IDENTIFIER, PACKAGE_3 as PACKAGE,
};

#[cfg(test)]
mod tests {
    #[test]
    fn the_packer_names_this_package_and_library() {
        assert_eq!(super::PACKAGE, env!("CARGO_PKG_NAME"));
        assert_eq!(super::LIB_NAME, env!("CARGO_CRATE_NAME"));
    }
}
