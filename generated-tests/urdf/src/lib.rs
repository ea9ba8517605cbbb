//! The vendored URDF robots (`mechanisms/urdf/`), each a module generated at
//! build time by `mechgen::Builder::urdf` (`panda_arm`, `ur5`, `tiago`,
//! `baxter`, `panda`), and `baxter_grasp`, the Baxter's two arms holding one
//! object (a mechanism file that imports the URDF and adds the closure).
#![no_std]

include!(concat!(env!("OUT_DIR"), "/robots.rs"));
