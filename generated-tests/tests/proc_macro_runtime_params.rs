//! The proc macro path and runtime parameters: `mechanism!` expands a YAML
//! file whose link lengths are runtime parameters; with the file's values it
//! agrees with the build.rs-generated four-bar, and with other values with the
//! interpreter at those values.

use generated_tests::{flat_matrix, max_diff, FlatPose};
use mechanisms::four_bar;
use mechgen::analysis::Evaluator;
use mechgen_runtime::SolveOptions;

mechgen_macros::mechanism!("../fixtures/four_bar_calibrated.yaml");

use four_bar_calibrated as cal;

#[test]
fn default_parameters_reproduce_the_folded_module() {
    let p = cal::Params::<f64>::default();
    assert_eq!(p.l1, 1.2);
    let q = four_bar::home::<f64>();
    assert!(
        max_diff(
            &cal::task_pose(&q, &p).flat(),
            &four_bar::task_pose(&q).flat()
        ) < 1e-15
    );
    let (a, b) = (
        cal::reduced_jacobian(&q, &p).unwrap(),
        four_bar::reduced_jacobian(&q).unwrap(),
    );
    assert!(max_diff(&flat_matrix(&a), &flat_matrix(&b)) < 1e-13);
}

#[test]
fn other_parameters_match_the_interpreter_at_those_values() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/four_bar_calibrated.yaml"
    );
    let m = mechgen::load_mechanism(std::path::Path::new(path)).unwrap_or_else(|d| panic!("{d}"));
    let mut ev = Evaluator::new(&m).unwrap();
    let p = cal::Params::<f64> {
        l1: 1.25,
        l3: 0.58,
        ..Default::default()
    };
    let index = |name: &str| m.parameters.iter().position(|x| x.name == name).unwrap();
    ev.params[index("l1")] = 1.25;
    ev.params[index("l3")] = 0.58;
    let (a, warm) = cal::split(&cal::home::<f64>());
    let sol = cal::solve_closure(&a, &warm, &SolveOptions::default(), &p).expect("still assembles");
    let q = cal::joints(&a, &sol.passive);
    assert!(
        ev.residual(&q).norm() < 1e-12,
        "interpreter agrees the loop is closed"
    );
    let n = ev.at(&q);
    assert!(max_diff(&cal::task_pose(&q, &p).flat(), &n.poses[0]) < 1e-12);
    let jc = cal::constraint_jacobian(&q, &p);
    let expected: Vec<f64> = (0..3)
        .flat_map(|i| (0..4).map(move |j| (i, j)))
        .map(|(i, j)| n.constraint_jacobian[(i, j)])
        .collect();
    assert!(max_diff(&flat_matrix(&jc), &expected) < 1e-12);
    // The calibrated lengths moved the mechanism: the folded module disagrees.
    assert!(
        max_diff(
            &cal::task_pose(&q, &p).flat(),
            &four_bar::task_pose(&q).flat()
        ) > 1e-3
    );
}

/// The runtime under another path, as a controller that re-exports it has.
pub(crate) use ::mechgen_runtime as rt_alias;

/// The macro's settings: a private module with only `task_pose` (and what it
/// calls), reaching the runtime through `crate::rt_alias`, compiles and
/// agrees with the full module.
mod selected {
    mechgen_macros::mechanism!(
        "../../mechanisms/four_bar.yaml",
        visibility = "pub(crate)",
        functions = "task_pose",
        runtime_path = "crate::rt_alias"
    );
}

#[test]
fn macro_settings_select_functions() {
    let q = four_bar::home::<f64>();
    assert_eq!(
        selected::four_bar::task_pose(&q).flat(),
        four_bar::task_pose(&q).flat()
    );
}

/// A wheeled robot through the proc macro: the same module as build.rs writes.
mod wheeled {
    mechgen_macros::mechanism!("../../mechanisms/mobile/unicycle.yaml");
}

#[test]
fn macro_expands_a_wheeled_robot() {
    let q = mechanisms::unicycle::home::<f64>();
    assert_eq!(
        wheeled::unicycle::annihilator(&q),
        mechanisms::unicycle::annihilator(&q)
    );
    assert_eq!(
        wheeled::unicycle::velocity(&q, &[0.5, -0.2]),
        mechanisms::unicycle::velocity(&q, &[0.5, -0.2])
    );
}
