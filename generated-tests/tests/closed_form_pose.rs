//! `closed_form_pose_and_reduced_jacobian` (the passive joints, task pose and
//! J̄ from the active joints in one body, where every loop has a closed form)
//! against the generic functions it replaces, `solve_closure_closed_form`
//! then `task_pose_and_reduced_jacobian`, to 1e-12 on every branch over each
//! mechanism's range of the active joints (the four-bar over θ1 ∈ [0.7228,
//! 2.2783]); the same `OutsideWorkspace` outside; and, independently of the
//! generic J̄, the fused pose's central differences in the active joints
//! against the fused J̄ (planar: the twist is the pose's rate).

use mechgen_runtime::{Branch, MechanismError, Pose2, Pose3};

mechgen_macros::mechanism!("../fixtures/watt_ii_six_bar.yaml");
mechgen_macros::mechanism!("../fixtures/scotch_yoke.yaml");
mechgen_macros::mechanism!("../fixtures/four_bar_far_home.yaml");
mechgen_macros::mechanism!("../fixtures/rssr_linkage.yaml");
mechgen_macros::mechanism!("../fixtures/rssr_short_coupler.yaml");
mechgen_macros::mechanism!("../fixtures/jansen_leg.yaml");

/// A pose as a flat list.
trait Flat {
    fn flat(&self) -> Vec<f64>;
}

impl Flat for Pose2<f64> {
    fn flat(&self) -> Vec<f64> {
        vec![self.x, self.y, self.phi]
    }
}

impl Flat for Pose3<f64> {
    fn flat(&self) -> Vec<f64> {
        let mut v = self.position.to_vec();
        v.extend(self.rotation.iter().flatten());
        v
    }
}

/// |a − b| / max(1, |b|), the largest over the entries.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// Every combination of branches.
fn all_branches<const K: usize>(home: [Branch; K]) -> Vec<[Branch; K]> {
    (0..1usize << K)
        .map(|mask| {
            let mut b = home;
            for (k, x) in b.iter_mut().enumerate() {
                if mask >> k & 1 == 1 {
                    *x = x.other();
                }
            }
            b
        })
        .collect()
}

/// The fused function against the generic ones at every point of `grid`
/// (active joints) on every branch, with at least `$min` = [inside, outside]
/// points compared inside the workspace and outside it.
macro_rules! fused_equals_generic {
    ($test:ident, $g:path, $grid:expr, $min:expr) => {
        #[test]
        fn $test() {
            use $g as g;
            let grid: Vec<[f64; g::N_ACTIVE]> = $grid;
            let (mut inside, mut outside) = (0usize, 0usize);
            for branch in all_branches(g::BRANCH) {
                for active in &grid {
                    let fused = g::closed_form_pose_and_reduced_jacobian(active, &branch);
                    let passive = match g::solve_closure_closed_form(active, &branch) {
                        Ok(p) => p,
                        Err(e) => {
                            match fused {
                                Err(MechanismError::OutsideWorkspace(f)) => {
                                    assert_eq!(f.dyad, e.dyad, "{active:?} {branch:?}");
                                    assert!(
                                        (f.margin - e.margin).abs()
                                            <= 1e-12 * e.margin.abs().max(1.0),
                                        "{active:?} {branch:?}: margin {} against {}",
                                        f.margin,
                                        e.margin
                                    );
                                }
                                other => panic!("{active:?} {branch:?}: {e:?}, fused {other:?}"),
                            }
                            outside += 1;
                            continue;
                        }
                    };
                    let q = g::joints(active, &passive);
                    let (pose, jbar) = match g::task_pose_and_reduced_jacobian(&q) {
                        Ok(v) => v,
                        Err(e) => {
                            assert!(
                                matches!(fused, Err(MechanismError::Singular(_))),
                                "{active:?} {branch:?}: {e:?}, fused {fused:?}"
                            );
                            continue;
                        }
                    };
                    let g::ClosedFormPoseAndJacobian {
                        passive: fp,
                        pose: fpose,
                        jbar: fjbar,
                    } = fused.unwrap_or_else(|e| {
                        panic!("{active:?} {branch:?}: the generic path solves, fused {e:?}")
                    });
                    let d = rel_diff(&fp, &passive);
                    assert!(d <= 1e-12, "{active:?} {branch:?}: passive {d:e}");
                    let d = rel_diff(&fpose.flat(), &pose.flat());
                    assert!(d <= 1e-12, "{active:?} {branch:?}: pose {d:e}");
                    let flat = |m: &[[f64; g::N_ACTIVE]; g::TWIST]| -> Vec<f64> {
                        m.iter().flatten().copied().collect()
                    };
                    // Norm-wise, to 1e-12 or, near a toggle, to the rounding
                    // both exact formulas carry there: 100 ε cond(J_cp).
                    let (fj, j) = (flat(&fjbar), flat(&jbar));
                    let scale = j.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                    let d = fj.iter().zip(&j).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
                    let sigma: [f64; g::N_PASSIVE] =
                        mechgen_runtime::singular_values(&g::partitions(&q).jcp);
                    let cond = sigma[0] / sigma[g::N_PASSIVE - 1];
                    let tol = 1e-12f64.max(100.0 * f64::EPSILON * cond);
                    assert!(
                        d <= tol,
                        "{active:?} {branch:?}: J_bar {d:e} > {tol:e} (cond {cond:e}; {fj:?} against {j:?})"
                    );
                    inside += 1;
                    // The planar pose's rate in the active joints is J̄'s
                    // column (central differences, away from the toggles).
                    if g::SPACE == mechgen_runtime::Space::Planar && fjbar.iter().flatten().all(|v| v.abs() < 50.0) {
                        let h = 1e-6;
                        for a in 0..g::N_ACTIVE {
                            let at = |s: f64| {
                                let mut x = *active;
                                x[a] += s;
                                g::closed_form_pose_and_reduced_jacobian(&x, &branch)
                                    .map(|f| f.pose.flat())
                            };
                            let (Ok(up), Ok(down)) = (at(h), at(-h)) else {
                                continue;
                            };
                            for row in 0..g::TWIST {
                                let fd = (up[row] - down[row]) / (2.0 * h);
                                assert!(
                                    (fd - fjbar[row][a]).abs() < 1e-6 * fd.abs().max(1.0),
                                    "{active:?} {branch:?}: d pose[{row}]/d active[{a}] {fd} against J_bar {}",
                                    fjbar[row][a]
                                );
                            }
                        }
                    }
                }
            }
            let min: [usize; 2] = $min;
            assert!(
                inside >= min[0] && outside >= min[1],
                "{inside} points inside and {outside} outside, fewer than {min:?}"
            );
        }
    };
}

/// `n + 1` points from `lo` to `hi`.
fn line(lo: f64, hi: f64, n: usize) -> Vec<[f64; 1]> {
    (0..=n)
        .map(|i| [lo + (hi - lo) * i as f64 / n as f64])
        .collect()
}

use std::f64::consts::PI;

fused_equals_generic!(
    four_bar,
    mechanisms::four_bar,
    line(0.7228, 2.2783, 400),
    [700, 0]
);
fused_equals_generic!(
    four_bar_outside,
    mechanisms::four_bar,
    [line(0.3, 0.72, 20), line(2.279, 2.9, 20)].concat(),
    [0, 80]
);
fused_equals_generic!(
    slider_crank,
    mechanisms::slider_crank,
    line(1.0 - PI, 1.0 + PI, 300),
    [500, 0]
);
fused_equals_generic!(
    six_bar_watt,
    mechanisms::six_bar_watt,
    line(1.2 - PI, 1.2 + PI, 300),
    [500, 0]
);
fused_equals_generic!(
    five_bar,
    mechanisms::five_bar,
    {
        let n = 30;
        (0..=n * n + 2 * n)
            .map(|k| {
                let (i, j) = (k / (n + 1), k % (n + 1));
                [1.6 + i as f64 / n as f64, 0.54 + j as f64 / n as f64]
            })
            .collect()
    },
    [1500, 0]
);
fused_equals_generic!(
    watt_ii_six_bar_fixture,
    watt_ii_six_bar,
    line(1.0 - PI, 1.0 + PI, 300),
    [300, 0]
);
fused_equals_generic!(
    scotch_yoke_fixture,
    scotch_yoke,
    line(0.4 - PI, 0.4 + PI, 300),
    [300, 0]
);
fused_equals_generic!(
    four_bar_far_home_fixture,
    four_bar_far_home,
    line(0.7228, 2.2783, 300),
    [500, 0]
);
fused_equals_generic!(
    rssr_linkage_fixture,
    rssr_linkage,
    line(0.0, 2.0 * PI, 300),
    [1000, 0]
);
fused_equals_generic!(
    jansen_leg_fixture,
    jansen_leg,
    line(0.0, 2.0 * PI, 300),
    [600, 0]
);
fused_equals_generic!(
    rssr_short_coupler_fixture,
    rssr_short_coupler,
    line(0.0, 2.0 * PI, 300),
    [300, 100]
);

/// The fused function in f32 agrees with f64 (1e-4 relative) over the
/// four-bar's range, on both branches.
#[test]
fn four_bar_in_f32() {
    use mechanisms::four_bar as g;
    for branch in all_branches(g::BRANCH) {
        for [t1] in line(0.75, 2.25, 100) {
            let g::ClosedFormPoseAndJacobian {
                passive: p,
                pose,
                jbar,
            } = g::closed_form_pose_and_reduced_jacobian(&[t1], &branch).expect("inside, regular");
            let g::ClosedFormPoseAndJacobian {
                passive: p32,
                pose: pose32,
                jbar: jbar32,
            } = g::closed_form_pose_and_reduced_jacobian(&[t1 as f32], &branch)
                .expect("inside, regular in f32");
            let wide = |v: &[f32]| v.iter().map(|&x| x as f64).collect::<Vec<_>>();
            let d = [
                rel_diff(&wide(&p32), &p),
                rel_diff(&wide(&[pose32.x, pose32.y, pose32.phi]), &pose.flat()),
                rel_diff(&wide(&jbar32.map(|r| r[0])), &jbar.map(|r| r[0])),
            ];
            assert!(d.iter().all(|&x| x < 1e-4), "{t1} {branch:?}: {d:?}");
        }
    }
}

/// The Jansen leg's closed form (three RRR dyads in sequence) against Newton
/// followed along the crank's whole turn in small steps from home (each step
/// warm-started at the one before): equal to 1e-10, angles within π of the
/// path, on home's branch.
#[test]
fn jansen_leg_closed_form_equals_newton_over_the_turn() {
    use jansen_leg as g;
    let options = mechgen_runtime::SolveOptions {
        max_iterations: 50,
        tolerance: 1e-14,
        ..mechgen_runtime::SolveOptions::default()
    };
    let home = g::home::<f64>();
    let (home_active, mut passive) = g::split(&home);
    for s in 0..=720 {
        let active = [home_active[0] + 2.0 * PI * s as f64 / 720.0];
        passive = g::solve_closure(&active, &passive, &options)
            .unwrap_or_else(|e| panic!("{active:?}: {e:?}"))
            .passive;
        let cf = g::solve_closure_closed_form(&active, &g::BRANCH).expect("inside");
        let d = passive
            .iter()
            .zip(&cf)
            .map(|(n, c)| {
                let d = (n - c).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d)
            })
            .fold(0.0, f64::max);
        assert!(
            d < 1e-10,
            "{active:?}: Newton {passive:?}, closed form {cf:?}"
        );
        let fused = g::closed_form_pose_and_reduced_jacobian(&active, &g::BRANCH).expect("regular");
        assert!(rel_diff(&fused.passive, &cf) < 1e-12);
    }
}
