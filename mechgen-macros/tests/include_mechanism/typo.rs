// (A build script that runs mechgen::Builder declares the cfg; this crate has none.)
#![allow(unexpected_cfgs)]
// A name that mechgen::Builder did not write.
mechgen_runtime::include_mechanism!("fourbar");

fn main() {}
