//! Generated code of mechanisms with dependent closure rows and idle motions
//! (docs/method.md "Dependent closure rows and idle motions"): the spatial
//! five-bar (a 6-D pose closure on a planar loop, a coaxial pair at the
//! cut) and the spherical 5R (a point closure on a spherical loop, its rows
//! in the reference chain's end frame). The generated `solve_closure` reaches
//! a regular configuration away from home, closes the loop as written (all
//! six / three rows, every joint of the file), and J̄ equals central
//! differences of the solved task pose.

use mechgen_runtime::SolveOptions;

mechgen_macros::mechanism!("../fixtures/five_bar_spatial.yaml");
mechgen_macros::mechanism!("../fixtures/spherical_5r.yaml");

/// Central differences of the solved task position against J̄'s rows.
macro_rules! check_jbar {
    ($g:ident, $active:expr) => {{
        use $g as g;
        let options = SolveOptions::default();
        let home = g::home::<f64>();
        let (_, warm) = g::split(&home);
        let solve = |a: [f64; g::N_ACTIVE]| {
            let s = g::solve_closure(&a, &warm, &options).expect("solves");
            assert!(s.residual <= 1e-12, "{}", s.residual);
            g::joints(&a, &s.passive)
        };
        let active: [f64; g::N_ACTIVE] = $active;
        let q = solve(active);
        let (_, jbar) = g::task_pose_and_reduced_jacobian(&q).expect("regular");
        let h = 1e-6;
        for col in 0..g::N_ACTIVE {
            let (mut up, mut down) = (active, active);
            up[col] += h;
            down[col] -= h;
            let (pu, pd) = (
                g::task_pose(&solve(up)).position,
                g::task_pose(&solve(down)).position,
            );
            for row in 0..3 {
                let fd = (pu[row] - pd[row]) / (2.0 * h);
                let got = jbar[row][col];
                assert!(
                    (fd - got).abs() < 1e-7,
                    "J_bar[{row}, {col}] = {got} vs {fd}"
                );
            }
        }
        q
    }};
}

#[test]
fn spatial_five_bar_solves_away_from_home_with_three_rows_and_one_joint_locked() {
    use five_bar_spatial as g;
    assert_eq!((g::N, g::N_PASSIVE, g::N_CONSTRAINTS), (5, 3, 3));
    assert_eq!(
        g::CONSTRAINT_ROWS,
        ["left-right.vy", "left-right.vz", "left-right.wx"]
    );
    let home = g::home::<f64>();
    let q = check_jbar!(
        five_bar_spatial,
        [home[g::joint::MOT1] + 0.05, home[g::joint::MOT2] - 0.04]
    );
    // The loop as written closes: both end frames coincide, every axis.
    let (a, b) = (g::pose_left(&q), g::pose_right(&q));
    for i in 0..3 {
        assert!((a.position[i] - b.position[i]).abs() < 1e-12);
        for j in 0..3 {
            assert!((a.rotation[i][j] - b.rotation[i][j]).abs() < 1e-12);
        }
    }
}

#[test]
fn spherical_five_bar_solves_with_its_rows_in_the_reference_end_frame() {
    use spherical_5r as g;
    assert_eq!((g::N, g::N_CONSTRAINTS), (4, 2));
    assert_eq!(
        g::CONSTRAINT_ROWS,
        ["left-right.vx@left", "left-right.vy@left"]
    );
    let home = g::home::<f64>();
    let q = check_jbar!(
        spherical_5r,
        [home[g::joint::A1] + 0.1, home[g::joint::B1] - 0.15]
    );
    let (a, b) = (g::pose_left(&q), g::pose_right(&q));
    for i in 0..3 {
        assert!(
            (a.position[i] - b.position[i]).abs() < 1e-12,
            "the point closure as written"
        );
    }
}
