//! Line–line dyads (RPP: one revolute, two prismatic joints; no square root)
//! on a held-out Scotch yoke (`fixtures/scotch_yoke.yaml`): recognised, the
//! generated closed form against Newton (by continuation) to 1e-12 over a full
//! turn of the crank and against the yoke's formulas by hand; one solution,
//! whatever branch is asked for.

use mechgen_runtime::{Branch, SolveOptions};
use std::f64::consts::PI;

mechgen_macros::mechanism!("../fixtures/scotch_yoke.yaml");

const R: f64 = 0.3;
const E: f64 = 0.1;

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

#[test]
fn the_yoke_is_one_line_line_dyad() {
    use scotch_yoke as g;
    assert_eq!(g::N_DYADS, 1);
    assert!(g::DYADS[0].contains("line-line"), "{}", g::DYADS[0]);
    assert_eq!(g::BRANCH, [Branch::Plus]);
}

#[test]
fn closed_form_equals_newton_and_the_formulas_over_a_full_turn() {
    use scotch_yoke as g;
    let options = SolveOptions {
        tolerance: 1e-15,
        ..SolveOptions::default()
    };
    let (home_active, mut passive) = g::split(&g::home::<f64>());
    let n = 720;
    let mut worst = 0.0f64;
    for k in 0..=n {
        let t1 = home_active[0] + 2.0 * PI * k as f64 / n as f64;
        let active = [t1];
        passive = g::solve_closure(&active, &passive, &options)
            .unwrap_or_else(|e| panic!("{t1}: {e:?}"))
            .passive;
        let cf = g::solve_closure_closed_form(&active, &g::BRANCH).expect("inside");
        let other = g::solve_closure_closed_form(&active, &[Branch::Minus]).expect("inside");
        assert_eq!(cf, other, "one solution whatever the branch");
        // By hand: the block keeps the yoke's orientation (pin = −t1), the
        // pin's height r sin t1 plus the slot s is the yoke's height e, and
        // the yoke follows the pin's x = r cos t1.
        let by_hand = [-t1, E - R * t1.sin(), R * t1.cos()];
        assert!(wrapped(cf[0], by_hand[0]) < 1e-12, "{t1}: pin {}", cf[0]);
        assert!(
            (cf[0] - g::home::<f64>()[1]).abs() <= PI + 1e-12,
            "pin within pi of home"
        );
        assert!((cf[1] - by_hand[1]).abs() < 1e-12, "{t1}: s {}", cf[1]);
        assert!((cf[2] - by_hand[2]).abs() < 1e-12, "{t1}: x {}", cf[2]);
        let res = g::constraint_residual(&g::joints(&active, &cf));
        assert!(res.iter().all(|r| r.abs() < 1e-12), "{t1}: {res:?}");
        let d = [
            wrapped(cf[0], passive[0]),
            (cf[1] - passive[1]).abs(),
            (cf[2] - passive[2]).abs(),
        ];
        for x in d {
            worst = worst.max(x);
        }
        assert!(
            d.iter().all(|&x| x < 1e-12),
            "{t1}: closed form {cf:?} vs Newton {passive:?}"
        );
        // Newton from the closed form is not a branch change.
        assert!(g::solve_closure(&active, &cf.map(|x| x + 1e-3), &options).is_ok());
    }
    println!("scotch yoke: closed form vs Newton, max difference {worst:.2e}");
}
