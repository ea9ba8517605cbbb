//! The front end's lowering: the mechanism files of the project lower to the
//! model paper-mechanisms.md describes (checked by forward kinematics at home),
//! and each construct of the format (repeat, include, universal/spherical,
//! rotations, runtime parameters, defaults) lowers as mechanism-format.md says.

use mechgen::model::BinOp;
use mechgen::model::{Constrain, Element, Expr, JointKind, Mechanism, Rotation, Space};
use mechgen::parse_mechanism;

/// The values of an element's numbers (compile-time parameters stay named
/// in the model, [`Expr::Named`]).
fn values(e: &Element) -> Vec<Option<f64>> {
    match e {
        Element::Translate(t) => t.iter().map(Expr::as_const).collect(),
        Element::Rotate(Rotation::Planar(a)) => vec![a.as_const()],
        Element::Rotate(Rotation::Rpy(v) | Rotation::ZAlong(v)) => {
            v.iter().map(Expr::as_const).collect()
        }
        Element::Rotate(Rotation::AxisAngle { axis, angle }) => {
            axis.iter().chain([angle]).map(Expr::as_const).collect()
        }
        Element::Joint(_) | Element::Coupled(_) => Vec::new(),
    }
}

use mechgen_test_support::mechanisms_dir;

fn load(name: &str) -> Mechanism {
    let path = mechanisms_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let source = format!("mechanisms/{name}");
    match parse_mechanism(&source, &text) {
        Ok(m) => m,
        Err(d) => panic!("{name} does not lower:\n{d}"),
    }
}

fn parse(text: &str) -> Mechanism {
    match parse_mechanism("test.yaml", text) {
        Ok(m) => m,
        Err(d) => panic!("does not lower:\n{d}"),
    }
}

fn parse_err(text: &str) -> String {
    match parse_mechanism("test.yaml", text) {
        Ok(m) => panic!("lowered, expected an error: {m:#?}"),
        Err(d) => d.to_string(),
    }
}

// --- a small forward kinematics, independent of the IR --------------------

type M4 = [[f64; 4]; 4];

fn eye() -> M4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn trans(v: [f64; 3]) -> M4 {
    let mut m = eye();
    m[0][3] = v[0];
    m[1][3] = v[1];
    m[2][3] = v[2];
    m
}

fn rot(r: [[f64; 3]; 3]) -> M4 {
    let mut m = eye();
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[i][j];
        }
    }
    m
}

fn axis_angle(a: [f64; 3], t: f64) -> [[f64; 3]; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let (x, y, z) = (a[0] / n, a[1] / n, a[2] / n);
    let (c, s) = (t.cos(), t.sin());
    let v = 1.0 - c;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ]
}

fn rpy(r: f64, p: f64, y: f64) -> [[f64; 3]; 3] {
    let rx = rot(axis_angle([1.0, 0.0, 0.0], r));
    let ry = rot(axis_angle([0.0, 1.0, 0.0], p));
    let rz = rot(axis_angle([0.0, 0.0, 1.0], y));
    let m = mul(&rz, &mul(&ry, &rx));
    [
        [m[0][0], m[0][1], m[0][2]],
        [m[1][0], m[1][1], m[1][2]],
        [m[2][0], m[2][1], m[2][2]],
    ]
}

fn ev(e: &Expr, m: &Mechanism) -> f64 {
    let params: Vec<f64> = m.parameters.iter().map(|p| p.value).collect();
    e.eval(&params)
}

fn joint_step(kind: JointKind, axis: [f64; 3], v: f64) -> M4 {
    match kind {
        JointKind::Revolute => rot(axis_angle(axis, v)),
        JointKind::Prismatic => trans([axis[0] * v, axis[1] * v, axis[2] * v]),
    }
}

fn chain_end(m: &Mechanism, chain: usize, q: &[f64]) -> M4 {
    let mut t = eye();
    for el in &m.chains[chain].elements {
        let step = match el {
            Element::Translate(v) => trans([ev(&v[0], m), ev(&v[1], m), ev(&v[2], m)]),
            Element::Rotate(Rotation::Planar(a)) => rot(axis_angle([0.0, 0.0, 1.0], ev(a, m))),
            Element::Rotate(Rotation::Rpy(v)) => rot(rpy(ev(&v[0], m), ev(&v[1], m), ev(&v[2], m))),
            Element::Rotate(Rotation::AxisAngle { axis, angle }) => rot(axis_angle(
                [ev(&axis[0], m), ev(&axis[1], m), ev(&axis[2], m)],
                ev(angle, m),
            )),
            Element::Rotate(Rotation::ZAlong(d)) => {
                let d = [ev(&d[0], m), ev(&d[1], m), ev(&d[2], m)];
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let cross = [-d[1], d[0], 0.0];
                let s = (cross[0] * cross[0] + cross[1] * cross[1]).sqrt();
                if s < 1e-12 {
                    if d[2] > 0.0 {
                        eye()
                    } else {
                        rot(axis_angle([1.0, 0.0, 0.0], std::f64::consts::PI))
                    }
                } else {
                    rot(axis_angle(cross, (d[2] / n).acos()))
                }
            }
            Element::Joint(j) => {
                let jt = &m.joints[*j];
                joint_step(jt.kind, jt.axis, q[*j])
            }
            Element::Coupled(c) => {
                let cj = &m.coupled[*c];
                let v = ev(&cj.multiplier, m) * q[cj.master] + ev(&cj.offset, m);
                joint_step(cj.kind, cj.axis, v)
            }
        };
        t = mul(&t, &step);
    }
    t
}

fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = a.rem_euclid(tau);
    if r > tau / 2.0 {
        r - tau
    } else {
        r
    }
}

/// Largest mismatch between the end frames of a closure's chains at `q`.
fn closure_residual(m: &Mechanism, q: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for c in &m.closures {
        let t0 = chain_end(m, c.chains[0], q);
        for &k in &c.chains[1..] {
            let t = chain_end(m, k, q);
            for i in 0..3 {
                worst = worst.max((t[i][3] - t0[i][3]).abs());
            }
            if c.constrain == Constrain::Pose {
                if m.space == Space::Planar {
                    let a0 = t0[1][0].atan2(t0[0][0]);
                    let a = t[1][0].atan2(t[0][0]);
                    worst = worst.max(wrap(a - a0).abs());
                } else {
                    for i in 0..3 {
                        for j in 0..3 {
                            worst = worst.max((t[i][j] - t0[i][j]).abs());
                        }
                    }
                }
            }
        }
    }
    worst
}

fn names(m: &Mechanism) -> Vec<&str> {
    m.joints.iter().map(|j| j.name.as_str()).collect()
}

// --- the project's mechanisms ----------------------------------------------

#[test]
fn four_bar_is_the_papers() {
    let m = load("four_bar.yaml");
    assert_eq!(m.name, "four_bar");
    assert_eq!(m.source, "mechanisms/four_bar.yaml");
    assert_eq!(m.space, Space::Planar);
    assert_eq!(names(&m), ["theta1", "theta2", "theta3", "theta4"]);
    assert_eq!(m.active(), [0]);
    assert_eq!(m.passive(), [1, 2, 3]);
    assert_eq!(m.joints[0].limits, Some((0.72, 2.27)));
    assert_eq!(m.home(), [1.5, 1.8141, 5.0562, 4.7420]);
    assert_eq!(m.chains.len(), 2);
    assert_eq!(m.chains[0].name, "chain1");
    assert_eq!(m.chains[0].joints(), [0, 2]);
    assert_eq!(m.chains[1].joints(), [1, 3]);
    // compile-time parameters stay named, with their values
    assert_eq!(
        values(&m.chains[0].elements[0]),
        [Some(-0.5), Some(0.0), Some(0.0)]
    );
    assert_eq!(
        values(&m.chains[0].elements[4]),
        [Some(2.0), Some(0.0), Some(0.0)]
    );
    assert_eq!(
        m.chains[0].elements[4],
        Element::Translate([
            Expr::Bin(
                BinOp::Add,
                Box::new(Expr::Named(3, 0.6)),
                Box::new(Expr::Named(4, 1.4))
            ),
            Expr::Num(0.0),
            Expr::Num(0.0)
        ])
    );
    assert_eq!(m.closures.len(), 1);
    assert_eq!(m.closures[0].chains, [0, 1]);
    assert_eq!(m.closures[0].constrain, Constrain::Pose);
    assert_eq!(m.end_effector, 0);
    assert_eq!(m.task, [2]);
    assert_eq!(m.constraint_count(), 3);
    assert!(m.parameters.iter().all(|p| !p.runtime));
    // the home of the paper is given to 4 digits
    assert!(closure_residual(&m, &m.home()) < 1e-3);
}

#[test]
fn planar_gough_stewart_closes_at_home() {
    let m = load("planar_gough_stewart.yaml");
    assert_eq!(
        names(&m),
        ["theta1", "d2", "theta3", "theta4", "d5", "theta6", "theta7", "d8", "theta9"]
    );
    assert_eq!(m.active(), [1, 4, 7]);
    assert_eq!(m.joints[1].kind, JointKind::Prismatic);
    assert_eq!(m.joints[1].axis, [1.0, 0.0, 0.0]);
    assert_eq!(m.constraint_count(), 6);
    assert_eq!(m.task, [0, 1, 2]);
    let q = m.home();
    assert!(
        closure_residual(&m, &q) < 1e-12,
        "{}",
        closure_residual(&m, &q)
    );
    let t = chain_end(&m, m.end_effector, &q);
    assert!(t[0][3].abs() < 1e-12 && t[1][3].abs() < 1e-12);
    assert!(wrap(t[1][0].atan2(t[0][0])).abs() < 1e-12);
    // leg lengths: |A_i - B_i|
    for (k, &j) in m.active().iter().enumerate() {
        let b = [90.0f64, 210.0, 330.0][k].to_radians();
        let g = [30.0f64, 150.0, 270.0][k].to_radians();
        let d = ((0.5 * g.cos() - 2.0 * b.cos()).powi(2) + (0.5 * g.sin() - 2.0 * b.sin()).powi(2))
            .sqrt();
        assert!((q[j] - d).abs() < 1e-12);
    }
}

#[test]
fn cooperating_arms_close_at_home() {
    let rigid = load("coop_arms_rigid.yaml");
    assert_eq!(names(&rigid), ["q11", "q12", "q13", "q21", "q22", "q23"]);
    assert_eq!(rigid.active().len(), 6);
    assert!(rigid.passive().is_empty());
    assert_eq!(rigid.constraint_count(), 3);
    assert!(closure_residual(&rigid, &rigid.home()) < 1e-6);
    let t = chain_end(&rigid, rigid.end_effector, &rigid.home());
    assert!((t[0][3]).abs() < 1e-6 && (t[1][3] - 1.5).abs() < 1e-6);

    let c = load("coop_arms_contacts.yaml");
    assert_eq!(
        names(&c),
        ["q11", "q12", "q13", "q21", "q22", "q23", "w1", "w2"]
    );
    assert_eq!(c.joints.len(), 8);
    assert_eq!(c.passive(), [6, 7]);
    assert_eq!(c.constraint_count(), 3);
    assert_eq!(c.chains[0].joints(), [0, 1, 2, 6]);
    assert_eq!(c.chains[1].joints(), [3, 4, 5, 7]);
    assert!(closure_residual(&c, &c.home()) < 1e-6);
}

#[test]
fn stewart_gough_is_written_once_with_repeat() {
    let m = load("stewart_gough_6ups.yaml");
    assert_eq!(m.space, Space::Spatial);
    assert_eq!(m.joints.len(), 36);
    assert_eq!(
        &names(&m)[..7],
        ["u1_x", "u1_y", "d1", "s1_x", "s1_y", "s1_z", "u2_x"]
    );
    assert_eq!(names(&m)[35], "s6_z");
    let chains: Vec<&str> = m.chains.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(chains, ["leg1", "leg2", "leg3", "leg4", "leg5", "leg6"]);
    let active: Vec<&str> = m
        .active()
        .iter()
        .map(|&i| m.joints[i].name.as_str())
        .collect();
    assert_eq!(active, ["d1", "d2", "d3", "d4", "d5", "d6"]);
    assert_eq!(m.constraint_count(), 30);
    assert_eq!(m.task, [0, 1, 2, 3, 4, 5]);
    assert_eq!(m.closures[0].chains, [0, 1, 2, 3, 4, 5]);
    for j in &m.joints {
        let n = j.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() < 1e-15, "{} axis not unit", j.name);
        if j.kind == JointKind::Prismatic {
            assert!((j.home - 1.1764245).abs() < 1e-7, "{} = {}", j.name, j.home);
        }
    }
    let q = m.home();
    assert!(
        closure_residual(&m, &q) < 1e-12,
        "{}",
        closure_residual(&m, &q)
    );
    let t = chain_end(&m, 0, &q);
    let want = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 1.0],
    ];
    for i in 0..3 {
        for j in 0..4 {
            assert!(
                (t[i][j] - want[i][j]).abs() < 1e-12,
                "T[{i}][{j}] = {}",
                t[i][j]
            );
        }
    }
    // every element of a list parameter is a model parameter, `b[1]` …;
    // leg 3 used b[3] = 105 degrees
    assert_eq!(m.parameters.len(), 15);
    assert_eq!(m.parameters[5].name, "b[3]");
    let Element::Translate(v) = &m.chains[2].elements[0] else {
        panic!()
    };
    assert!((ev(&v[0], &m) - 105f64.to_radians().cos()).abs() < 1e-15);
}

#[test]
fn panda_is_serial() {
    let m = load("panda.yaml");
    assert_eq!(names(&m), ["q1", "q2", "q3", "q4", "q5", "q6", "q7"]);
    assert!(m.closures.is_empty());
    assert_eq!(m.chains.len(), 1);
    assert_eq!(m.end_effector, 0);
    assert_eq!(m.task, [0, 1, 2, 3, 4, 5]);
    assert_eq!(m.constraint_count(), 0);
    assert_eq!(m.joints[3].limits, Some((-3.0718, -0.0698)));
    assert_eq!(m.joints[5].limits, Some((-0.0175, 3.7525)));
    assert_eq!(m.home(), [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    // `origin` is translate then rotate rpy
    assert_eq!(
        m.chains[0].elements[0],
        Element::Translate([Expr::Num(0.0), Expr::Num(0.0), Expr::Num(0.333)])
    );
    assert!(matches!(
        m.chains[0].elements[1],
        Element::Rotate(Rotation::Rpy(_))
    ));
    // flange pose at home, from the modified-DH parameters of the Panda
    let t = chain_end(&m, 0, &m.home());
    let want = [
        [0.707388269167, -0.706825181105, 0.0, 0.307019570052],
        [-0.706825181105, -0.707388269167, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.590269558277],
    ];
    for i in 0..3 {
        for j in 0..4 {
            assert!(
                (t[i][j] - want[i][j]).abs() < 1e-9,
                "T[{i}][{j}] = {}",
                t[i][j]
            );
        }
    }
}

// --- constructs of the format ----------------------------------------------

#[test]
fn defaults() {
    let m = parse(
        "format: 1\nname: d\nspace: planar\njoints:\n  a: { type: revolute, actuated: true }\n  b: { type: prismatic, home: 0.5 }\nchains:\n  c1: [{ joint: a }, { joint: b }]\n",
    );
    assert_eq!(m.joints[0].axis, [0.0, 0.0, 1.0]);
    assert_eq!(m.joints[1].axis, [1.0, 0.0, 0.0]);
    assert!(m.joints[0].actuated && !m.joints[1].actuated);
    assert_eq!(
        m.joints[0].home, 0.0,
        "an active joint without home starts at 0"
    );
    assert_eq!(m.joints[0].limits, None);
    assert_eq!(m.end_effector, 0, "the one chain of a serial mechanism");
    assert_eq!(m.task, [0, 1, 2]);
    assert_eq!(m.description, None);

    let m = parse(
        "format: 1\nname: d\nspace: spatial\njoints:\n  a: { type: revolute, home: 0 }\n  b: { type: revolute, home: 0 }\nchains:\n  c1: [{ joint: a }]\n  c2: [{ joint: b }]\nclosures:\n  - chains: [c2, c1]\n",
    );
    assert_eq!(m.end_effector, 1, "the first chain of the first closure");
    assert_eq!(m.closures[0].chains, [1, 0]);
    assert_eq!(m.closures[0].constrain, Constrain::Pose);
    assert_eq!(m.task, [0, 1, 2, 3, 4, 5]);
}

#[test]
fn task_is_sorted_twist_rows() {
    let m = parse(
        "format: 1\nname: t\nspace: spatial\njoints:\n  a: { type: revolute, actuated: true }\nchains:\n  c: [{ joint: a }]\ntask: [rz, x, ry]\n",
    );
    assert_eq!(m.task, [0, 4, 5]);
    let m = parse(
        "format: 1\nname: t\nspace: planar\njoints:\n  a: { type: revolute, actuated: true }\nchains:\n  c: [{ joint: a }]\ntask: [phi, y]\n",
    );
    assert_eq!(m.task, [1, 2]);
}

#[test]
fn universal_and_spherical_expand() {
    let m = parse(
        "format: 1\nname: us\nspace: spatial\njoints:\n  u: { type: universal, actuated: true, limits: [-1, 1], home: [0.1, 0.2] }\n  s: { type: spherical, home: [0.3, 0.4, 0.5] }\nchains:\n  c: [{ joint: u }, { translate: [0, 0, 1] }, { joint: s }]\n",
    );
    assert_eq!(names(&m), ["u_x", "u_y", "s_x", "s_y", "s_z"]);
    assert_eq!(m.joints[0].axis, [1.0, 0.0, 0.0]);
    assert_eq!(m.joints[1].axis, [0.0, 1.0, 0.0]);
    assert_eq!(m.joints[4].axis, [0.0, 0.0, 1.0]);
    assert!(
        m.joints[0].actuated && m.joints[1].actuated,
        "actuated applies to every part"
    );
    assert!(!m.joints[2].actuated);
    assert_eq!(m.joints[1].limits, Some((-1.0, 1.0)));
    assert_eq!(m.home(), [0.1, 0.2, 0.3, 0.4, 0.5]);
    assert!(m.joints.iter().all(|j| j.kind == JointKind::Revolute));
    assert_eq!(m.chains[0].joints(), [0, 1, 2, 3, 4]);
    assert_eq!(m.chains[0].elements.len(), 6);
}

#[test]
fn include_shares_a_prefix() {
    let m = parse(
        "format: 1\nname: tree\nspace: planar\njoints:\n  a: { type: revolute, actuated: true }\n  b: { type: revolute, home: 0 }\n  c: { type: revolute, home: 0 }\nchains:\n  left:\n    - include: trunk\n    - joint: b\n  right:\n    - include: trunk\n    - joint: c\n  trunk:\n    - translate: [1, 0]\n    - joint: a\nend_effector: left\n",
    );
    let trunk = vec![
        Element::Translate([Expr::Num(1.0), Expr::Num(0.0), Expr::Num(0.0)]),
        Element::Joint(0),
    ];
    assert_eq!(m.chains[0].name, "left");
    assert_eq!(m.chains[0].elements[..2], trunk[..]);
    assert_eq!(m.chains[0].elements[2], Element::Joint(1));
    assert_eq!(m.chains[1].elements[..2], trunk[..]);
    assert_eq!(m.chains[1].elements[2], Element::Joint(2));
    assert_eq!(m.chains[2].elements, trunk);
    assert_eq!(m.end_effector, 0);
}

#[test]
fn repeat_with_a_list_of_values() {
    let m = parse(
        "format: 1\nname: r\nspace: planar\nparameters:\n  x: [10, 20, 30, 40]\njoints:\n  base: { type: revolute, actuated: true }\nchains:\n  c0: [{ joint: base }]\nrepeat:\n  - for: { k: [1, 2, 4] }\n    joints:\n      j{k}: { type: prismatic, home: \"x[k] / 10 + k\" }\n    chains:\n      c{k}:\n        - include: c0\n        - translate: [\"x[k]\", k]\n        - joint: j{k}\nclosures:\n  - chains: [c1, c2, c4]\n",
    );
    assert_eq!(names(&m), ["base", "j1", "j2", "j4"]);
    assert_eq!(m.home(), [0.0, 2.0, 4.0, 8.0]);
    let chains: Vec<&str> = m.chains.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(chains, ["c0", "c1", "c2", "c4"]);
    assert_eq!(
        m.chains[3].elements,
        vec![
            Element::Joint(0),
            Element::Translate([Expr::Named(3, 40.0), Expr::Num(4.0), Expr::Num(0.0)]),
            Element::Joint(3),
        ]
    );
    assert_eq!(m.end_effector, 1);
}

#[test]
fn rotations_in_their_four_forms() {
    let m = parse(
        "format: 1\nname: rot\nspace: spatial\nparameters:\n  s: 2\njoints:\n  a: { type: revolute, actuated: true, axis: [0, s, 0] }\n  p: { type: prismatic, actuated: true, axis: y }\nchains:\n  c:\n    - rotate: { rpy: [0.1, 0.2, 0.3] }\n    - rotate: { axis: [0, 0, s], angle: pi / 2 }\n    - rotate: { axis: x, angle: 1 }\n    - rotate: { z_along: [1, 0, 1] }\n    - origin: { rpy: [0, 0, 1] }\n    - origin: { xyz: [1, 2, 3] }\n    - joint: a\n    - joint: p\n",
    );
    let e = &m.chains[0].elements;
    assert_eq!(e.len(), 8);
    assert_eq!(
        e[0],
        Element::Rotate(Rotation::Rpy([
            Expr::Num(0.1),
            Expr::Num(0.2),
            Expr::Num(0.3)
        ]))
    );
    // an axis naming a parameter is kept as written (the IR normalises it)
    assert_eq!(
        e[1],
        Element::Rotate(Rotation::AxisAngle {
            axis: [Expr::Num(0.0), Expr::Num(0.0), Expr::Named(0, 2.0)],
            angle: Expr::Num(std::f64::consts::FRAC_PI_2)
        })
    );
    assert_eq!(
        e[2],
        Element::Rotate(Rotation::AxisAngle {
            axis: [Expr::Num(1.0), Expr::Num(0.0), Expr::Num(0.0)],
            angle: Expr::Num(1.0)
        })
    );
    assert_eq!(
        e[3],
        Element::Rotate(Rotation::ZAlong([
            Expr::Num(1.0),
            Expr::Num(0.0),
            Expr::Num(1.0)
        ]))
    );
    assert_eq!(
        e[4],
        Element::Rotate(Rotation::Rpy([
            Expr::Num(0.0),
            Expr::Num(0.0),
            Expr::Num(1.0)
        ]))
    );
    assert_eq!(
        e[5],
        Element::Translate([Expr::Num(1.0), Expr::Num(2.0), Expr::Num(3.0)])
    );
    assert_eq!(m.joints[0].axis, [0.0, 1.0, 0.0]);
    assert_eq!(m.joints[1].axis, [0.0, 1.0, 0.0]);

    let m = parse(
        "format: 1\nname: rot\nspace: planar\njoints:\n  a: { type: revolute, actuated: true }\nchains:\n  c: [{ rotate: deg(90) }, { joint: a }]\n",
    );
    assert_eq!(
        m.chains[0].elements[0],
        Element::Rotate(Rotation::Planar(Expr::Num(std::f64::consts::FRAC_PI_2)))
    );
}

#[test]
fn runtime_parameters_stay_symbolic() {
    let m = parse(
        "format: 1\nname: cal\nspace: planar\nparameters:\n  l0: 1.0\n  l1: { value: 1.2, runtime: true }\n  l2: { value: 3, runtime: false }\n  half: l1 / 2\n  l3: { value: l0 * 2, runtime: true }\njoints:\n  a: { type: revolute, actuated: true, limits: [-l1, l1], home: half }\nchains:\n  c:\n    - joint: a\n    - translate: [l1, l0 + l2]\n    - translate: [half, l3]\n",
    );
    let p: Vec<(&str, f64, bool)> = m
        .parameters
        .iter()
        .map(|p| (p.name.as_str(), p.value, p.runtime))
        .collect();
    assert_eq!(
        p,
        [
            ("l0", 1.0, false),
            ("l1", 1.2, true),
            ("l2", 3.0, false),
            ("half", 0.6, false),
            ("l3", 2.0, true)
        ]
    );
    assert_eq!(m.runtime_parameters().len(), 2);
    assert_eq!(m.joints[0].home, 0.6, "home at the runtime default");
    assert_eq!(m.joints[0].limits, Some((-1.2, 1.2)));
    assert_eq!(
        m.chains[0].elements[1],
        Element::Translate([
            Expr::Param(1),
            Expr::Bin(
                BinOp::Add,
                Box::new(Expr::Named(0, 1.0)),
                Box::new(Expr::Named(2, 3.0))
            ),
            Expr::Num(0.0)
        ])
    );
    assert_eq!(
        m.chains[0].elements[2],
        Element::Translate([
            Expr::Bin(
                BinOp::Div,
                Box::new(Expr::Param(1)),
                Box::new(Expr::Num(2.0))
            ),
            Expr::Param(4),
            Expr::Num(0.0)
        ])
    );
    // list parameters cannot be runtime
    let e = parse_err(
        "format: 1\nname: cal\nspace: planar\nparameters:\n  b: { value: [1, 2], runtime: true }\njoints:\n  a: { type: revolute, actuated: true }\nchains:\n  c: [{ joint: a }]\n",
    );
    assert!(
        e.contains("list parameter `b` cannot be a runtime parameter"),
        "{e}"
    );
    // an axis must be known when generating code
    let e = parse_err(
        "format: 1\nname: cal\nspace: spatial\nparameters:\n  k: { value: 1, runtime: true }\njoints:\n  a: { type: revolute, actuated: true, axis: [k, 0, 0] }\nchains:\n  c: [{ joint: a }]\n",
    );
    assert!(e.contains("runtime parameter"), "{e}");
}

#[test]
fn numbers_are_expressions_everywhere() {
    let m = parse(
        "format: 1\nname: n\nspace: planar\nparameters:\n  a: 2\n  b: a^2 + 1e-3\n  c: '-2^2'\n  d: .5\njoints:\n  q: { type: revolute, actuated: true, home: \"atan2(1, 1)\" }\nchains:\n  c: [{ translate: [b, c] }, { translate: [d, sqrt(16)] }, { joint: q }]\n",
    );
    assert_eq!(
        values(&m.chains[0].elements[0]),
        [Some(4.001), Some(-4.0), Some(0.0)]
    );
    assert_eq!(
        m.chains[0].elements[1],
        Element::Translate([Expr::Named(3, 0.5), Expr::Num(4.0), Expr::Num(0.0)])
    );
    assert!((m.joints[0].home - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
}

#[test]
fn several_errors_are_reported_together() {
    let e = parse_err(
        "format: 2\nname: Bad\nspace: planar\njoints:\n  a: { type: revolute }\nchains:\n  c: [{ joint: b }]\n",
    );
    assert!(e.contains("unsupported format"), "{e}");
    assert!(e.contains("not snake_case"), "{e}");
    assert!(e.contains("passive joint `a` has no `home`"), "{e}");
    assert!(e.contains("undefined joint `b`"), "{e}");
    assert!(e.contains("error: 5 problems in test.yaml"), "{e}");
}
