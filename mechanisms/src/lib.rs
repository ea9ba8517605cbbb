//! The mechanisms of `mechanisms/*.yaml`, compiled by mechgen: one module per
//! file (`four_bar`, `planar_gough_stewart`, …), generic over the scalar and
//! usable from `#![no_std]` code.
#![no_std]

include!(concat!(env!("OUT_DIR"), "/mechanisms.rs"));
