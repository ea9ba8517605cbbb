//! The README's "Getting started", as a crate that CI builds and tests: its
//! `Cargo.toml`, `build.rs` and these lines are the README's snippets
//! (`tests/snippets.rs` checks that every Rust and TOML snippet of the README
//! and of `docs/` is in this crate or in `mechanisms/firmware`).
#![no_std]

use mechgen_runtime::{Matrix, MechanismError, Real};

pub mod control_loop;
pub mod docs_snippets;

// src/lib.rs
mechgen_runtime::include_mechanism!("four_bar");

/// The same module from the proc macro (the path is relative to this file).
pub mod proc_macro_form {
    mechgen_macros::mechanism!("../../four_bar.yaml");
}

/// The four-bar's reduced Jacobian J̄ (eq. 8) at crank angle `theta1`: the
/// passive joints by the loop-closure solve (eq. 5) from home, then J̄ there.
/// `no_std`, `f32` or `f64`: [`MechanismError`] takes both errors with `?`.
pub fn crank_jacobian<T: Real>(
    theta1: T,
) -> Result<Matrix<T, { four_bar::TWIST }, { four_bar::N_ACTIVE }>, MechanismError<T>> {
    let (_, warm_start) = four_bar::split(&four_bar::home::<T>());
    let sol = four_bar::solve_closure(&[theta1], &warm_start, &Default::default())?;
    let q = four_bar::joints(&[theta1], &sol.passive);
    Ok(four_bar::reduced_jacobian(&q)?)
}
