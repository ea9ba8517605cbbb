//! f32 against f64 over the workspace of every mechanism of `mechanisms/`:
//! seeded configurations (`generated_tests::configurations`), each rounded to
//! f32 and evaluated in both precisions. Per function, the observed maximum
//! over the samples of the normwise relative error
//! `‖x₃₂ − x₆₄‖∞ / ‖x₆₄‖∞` (and of the absolute error `‖x₃₂ − x₆₄‖∞`).
//! The f32 error includes rounding θ to f32.
//!
//! Prints the table of `docs/embedded.md`:
//! `cargo test -p generated-tests --test f32_accuracy -- --nocapture`

use generated_tests::{configurations, flat_matrix, interpreter, FlatPose};
use mechgen_firmware_example::control::control_step;
use mechgen_runtime::SolveOptions;

const SAMPLES: usize = 100;

#[derive(Default, Clone, Copy)]
struct Err {
    rel: f64,
    abs: f64,
}

impl Err {
    fn add(&mut self, f32s: &[f64], f64s: &[f64]) {
        assert_eq!(f32s.len(), f64s.len());
        let abs = f32s
            .iter()
            .zip(f64s)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let scale = f64s.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let rel = if scale > 0.0 { abs / scale } else { abs };
        self.rel = self.rel.max(rel);
        self.abs = self.abs.max(abs);
    }
}

/// Per function: FK (task pose and every chain's pose), stacked J, J̄, the
/// closure solve (from a warm start 1e-3 off) and the rates of a control step
/// toward the task pose of the next sample (the runtime's law).
const FUNCTIONS: [&str; 6] = [
    "task_pose",
    "chain_poses",
    "stacked_jacobian",
    "reduced_jacobian",
    "solve_closure",
    "control step (runtime law)",
];

macro_rules! measure {
    ($m:ident, seed = $seed:expr) => {{
        use mechanisms::$m as g;
        let (m, ev) = interpreter(stringify!($m));
        let qs: Vec<[f64; g::N]> = configurations(&m, &ev, SAMPLES, $seed)
            .into_iter()
            .map(|q| q.try_into().expect("N joints"))
            .collect();
        let mut e = [Err::default(); FUNCTIONS.len()];
        let mut solved = 0usize;
        for (i, q) in qs.iter().enumerate() {
            let q32: [f32; g::N] = q.map(|x| x as f32);
            e[0].add(&g::task_pose(&q32).flat(), &g::task_pose(q).flat());
            let (c32, c64) = (g::chain_poses(&q32), g::chain_poses(q));
            for (a, b) in c32.iter().zip(&c64) {
                e[1].add(&a.flat(), &b.flat());
            }
            e[2].add(
                &flat_matrix(&g::stacked_jacobian(&q32)),
                &flat_matrix(&g::stacked_jacobian(q)),
            );
            let (j32, j64) = (
                g::reduced_jacobian(&q32).expect("f32"),
                g::reduced_jacobian(q).expect("f64"),
            );
            e[3].add(&flat_matrix(&j32), &flat_matrix(&j64));
            // The closure from a warm start 1e-3 off, against the f64 solution.
            let (a64, p64) = g::split(q);
            let (a32, _) = g::split(&q32);
            let mut warm = p64.map(|x| x as f32);
            for (k, w) in warm.iter_mut().enumerate() {
                *w += 1e-3 * (((i + k) % 3) as f32 - 1.0);
            }
            if let Ok(sol) = g::solve_closure(&a32, &warm, &SolveOptions::default()) {
                solved += 1;
                let p: Vec<f64> = sol.passive.iter().map(|&x| x as f64).collect();
                e[4].add(&p, &p64);
            }
            // A control step toward the task pose of the next sample.
            let other = &qs[(i + 1) % qs.len()];
            let d64 = g::task_pose(other);
            let d32 = g::task_pose(&other.map(|x| x as f32));
            let k = [1.0; g::N_TASK];
            let s64 = control_step(&g::Model, &a64, &p64, &d64, &k, &SolveOptions::default())
                .expect("f64 step");
            let s32 = control_step(
                &g::Model,
                &a32,
                &p64.map(|x| x as f32),
                &d32,
                &k.map(|x| x as f32),
                &SolveOptions::default(),
            )
            .expect("f32 step");
            let u: Vec<f64> = s32.rates.iter().map(|&x| x as f64).collect();
            e[5].add(&u, &s64.rates);
        }
        (stringify!($m), e, solved, qs.len(), g::N_PASSIVE)
    }};
}

#[test]
#[allow(clippy::vec_init_then_push)] // the pushes are for_each_mechanism!'s expansion
fn f32_against_f64_over_the_workspace() {
    let mut rows = Vec::new();
    macro_rules! row {
        ($m:ident) => {
            // seeds 21, 22, … in the order of `mechanisms::MECHANISMS`
            let seed = 21 + rows.len() as u64;
            rows.push(measure!($m, seed = seed));
        };
    }
    mechanisms::for_each_mechanism!(row);
    println!("\nf32 vs f64, {SAMPLES} seeded configurations per mechanism: max relative error ‖x₃₂ − x₆₄‖∞ / ‖x₆₄‖∞ (max absolute error)\n");
    print!("| mechanism |");
    for f in FUNCTIONS {
        print!(" {f} |");
    }
    println!("\n|---|{}", "---|".repeat(FUNCTIONS.len()));
    for (name, e, solved, n, np) in &rows {
        print!("| {name} |");
        for (k, x) in e.iter().enumerate() {
            if k == 4 && *np == 0 {
                print!(" – (n_p = 0) |");
            } else if k == 4 && *solved < *n {
                print!(" {:.1e} ({:.1e}; {solved}/{n} solved) |", x.rel, x.abs);
            } else {
                print!(" {:.1e} ({:.1e}) |", x.rel, x.abs);
            }
        }
        println!();
    }
    println!();
    for (name, e, solved, n, _) in &rows {
        assert_eq!(solved, n, "{name}: every f32 closure solve converges");
        for (k, x) in e.iter().enumerate() {
            // J̄ and the control step divide by J_cp and G: their f32 error
            // grows with the conditioning (the Gepetto robots' loops have
            // σ_min(J_cp) ≈ 1e-3: the Delta's control step measures 3.1e-3);
            // the kinematics themselves stay below 1e-3.
            let bound = if k >= 3 { 1e-2 } else { 1e-3 };
            assert!(
                x.rel < bound,
                "{name} {}: relative error {:.2e}",
                FUNCTIONS[k],
                x.rel
            );
        }
    }
}
