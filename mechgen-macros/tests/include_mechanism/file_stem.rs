// (A build script that runs mechgen::Builder declares the cfg; this crate has none.)
#![allow(unexpected_cfgs)]
// The user passes the file name instead of the mechanism's `name:`.
mechgen_runtime::include_mechanism!("four_bar.yaml");

fn main() {}
