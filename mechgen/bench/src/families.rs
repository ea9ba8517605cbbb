//! The synthetic families of the growth study, as mechanism files (YAML
//! text): serial planar chains of `n` revolute joints, and planar platforms
//! with `legs` RPR legs. Shared by `build.rs` (which generates and compiles
//! them) and `bench-growth` (which times their generation in-process).
//!
//! Platform case: each leg has 3 joints (passive R, active P, passive R) and
//! adds 3 constraint rows against the reference leg, so with L legs
//! n = 3L, n_a = L, n_p = 2L and r = 3(L − 1): n_p = r only for L = 3; for
//! L > 3, n_p < r (J_cp tall, of full column rank) — the general case, with
//! r − n_p = L − 3 consistency rows C θ̇_a = 0: redundantly actuated.

/// Sizes of the serial family.
pub const SERIAL: [usize; 6] = [2, 4, 8, 16, 32, 64];
/// Sizes of the platform family.
pub const PLATFORM: [usize; 10] = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12];

/// A serial planar chain of `n` revolute joints, links of 1/n·2 m.
pub fn serial_yaml(n: usize) -> String {
    let mut s = format!(
        "format: 1\nname: serial_{n}\ndescription: synthetic serial planar chain of {n} joints\nspace: planar\njoints:\n"
    );
    for i in 1..=n {
        s.push_str(&format!(
            "  q{i}: {{ type: revolute, actuated: true, home: {:.3} }}\n",
            0.1 + 0.01 * i as f64
        ));
    }
    s.push_str("chains:\n  arm:\n");
    let link = 2.0 / n as f64;
    for i in 1..=n {
        s.push_str(&format!(
            "    - joint: q{i}\n    - translate: [{link}, 0]\n"
        ));
    }
    s.push_str("end_effector: arm\n");
    s
}

/// A planar platform with `legs` RPR legs: base joints on a circle of radius
/// 2, platform points on a circle of radius 0.5, home at the origin, φ = 0.
pub fn platform_yaml(legs: usize) -> String {
    let (rb, rp) = (2.0f64, 0.5f64);
    let mut joints = String::new();
    let mut chains = String::new();
    for i in 1..=legs {
        let t = std::f64::consts::TAU * (i - 1) as f64 / legs as f64;
        let b = std::f64::consts::FRAC_PI_2 + t;
        let g = std::f64::consts::FRAC_PI_6 + t;
        let (bx, by) = (rb * b.cos(), rb * b.sin());
        let (dx, dy) = (rp * g.cos() - bx, rp * g.sin() - by);
        let a = dy.atan2(dx);
        joints.push_str(&format!(
            "  r{i}: {{ type: revolute, home: {a:.17} }}\n  d{i}: {{ type: prismatic, actuated: true, home: {:.17} }}\n  s{i}: {{ type: revolute, home: {:.17} }}\n",
            dx.hypot(dy),
            g + std::f64::consts::PI - a
        ));
        chains.push_str(&format!(
            "  leg{i}:\n    - translate: [{bx:.17}, {by:.17}]\n    - joint: r{i}\n    - joint: d{i}\n    - joint: s{i}\n    - translate: [{rp}, 0]\n    - rotate: {:.17}\n",
            std::f64::consts::PI - g
        ));
    }
    let names: Vec<String> = (1..=legs).map(|i| format!("leg{i}")).collect();
    format!(
        "format: 1\nname: platform_{legs}\ndescription: synthetic planar platform with {legs} RPR legs\nspace: planar\njoints:\n{joints}chains:\n{chains}closures:\n  - chains: [{}]\n    constrain: pose\nend_effector: leg1\ntask: [x, y, phi]\n",
        names.join(", ")
    )
}
