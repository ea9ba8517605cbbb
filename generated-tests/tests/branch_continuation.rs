//! Assembly modes are kept: `eval` reaches far configurations by continuation
//! from home, and the generated `solve_closure` reports a change of mode.
//!
//! On held-out mechanisms written for this test only (`fixtures/`: a Watt II
//! six-bar, a spatial RSSR linkage and Clavel's Delta robot) and on the
//! four-bar, against closed forms derived here: circle–circle intersections
//! for the planar dyads, the Paden–Kahan "rotation to a distance" for the
//! RSSR's rocker, the three-sphere intersection for the Delta. "Continuous"
//! means: the closed form of home's mode, unwrapped along a fine path
//! (0.005 rad steps) from home, so an answer 2π off the path fails too.

#![allow(clippy::needless_range_loop)] // index loops mirror the legs and joints

use mechgen::model::Mechanism;
use mechgen_cli::cli::eval;
use mechgen_cli::cli::json::Json;
use mechgen_runtime::{determinant, SolveError, SolveOptions};
use std::f64::consts::PI;
use std::path::PathBuf;

mechgen_macros::mechanism!("../fixtures/watt_ii_six_bar.yaml");
mechgen_macros::mechanism!("../fixtures/rssr_linkage.yaml");
mechgen_macros::mechanism!("../fixtures/clavel_delta.yaml");

fn fixture(name: &str) -> Mechanism {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(format!("{name}.yaml"));
    mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"))
}

fn field<'a>(json: &'a Json, key: &str) -> &'a Json {
    match json {
        Json::Obj(pairs) => &pairs.iter().find(|(k, _)| k == key).expect(key).1,
        _ => panic!("not an object"),
    }
}

fn num(json: &Json) -> f64 {
    match json {
        Json::Num(v) => *v,
        other => panic!("not a number: {other:?}"),
    }
}

/// `eval --set …` (or `--from`): (solved, residual, joints in order, error).
struct Evaluated {
    solved: bool,
    residual: f64,
    q: Vec<f64>,
    error: Option<String>,
}

fn eval_from(m: &Mechanism, sets: &[(&str, f64)], from: &[(&str, f64)]) -> Evaluated {
    let idx = |s: &[(&str, f64)]| -> Vec<(usize, f64)> {
        s.iter()
            .map(|(n, v)| (m.joints.iter().position(|j| j.name == *n).expect(n), *v))
            .collect()
    };
    let e = eval::evaluate_from(m, &idx(sets), &idx(from)).expect("evaluates");
    let q = match field(&e.json, "joints") {
        Json::Obj(pairs) => pairs.iter().map(|(_, v)| num(v)).collect(),
        _ => panic!("joints"),
    };
    let error = match &e.json {
        Json::Obj(pairs) => pairs
            .iter()
            .find(|(k, _)| k == "error")
            .map(|(_, v)| match v {
                Json::Str(s) => s.clone(),
                _ => panic!("error is a string"),
            }),
        _ => None,
    };
    assert_eq!(e.solved, error.is_none());
    Evaluated {
        solved: e.solved,
        residual: num(field(&e.json, "residual")),
        q,
        error,
    }
}

/// The passive joints of a success; a `BranchChanged` is counted in
/// `reported` after checking that its invariant really changed sign.
fn solved<const NP: usize>(
    r: Result<mechgen_runtime::ClosureSolution<f64, NP>, SolveError<f64>>,
    reported: &mut usize,
) -> Option<[f64; NP]> {
    match r {
        Ok(s) => Some(s.passive),
        Err(SolveError::BranchChanged {
            residual,
            at_start,
            at_solution,
            ..
        }) => {
            assert!(residual <= 1e-12 && at_start * at_solution <= 0.0);
            *reported += 1;
            None
        }
        Err(_) => None,
    }
}

/// The default options, and the same without the step clamp (a poor warm
/// start then jumps more often: every jump must still be reported).
fn both_options() -> [SolveOptions<f64>; 2] {
    let d = SolveOptions::default();
    [
        d,
        SolveOptions {
            max_step: f64::INFINITY,
            ..d
        },
    ]
}

/// `a − b` wrapped to (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

/// The closed form `f(active)` (angles, any 2π offset) unwrapped along the
/// straight line from `from` to `to`, starting at `start`.
fn continuous(
    f: &dyn Fn(&[f64]) -> Option<Vec<f64>>,
    from: &[f64],
    to: &[f64],
    start: &[f64],
) -> Vec<f64> {
    let span = from
        .iter()
        .zip(to)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let steps = ((span / 0.005).ceil() as usize).max(1);
    let mut cur = start.to_vec();
    for k in 1..=steps {
        let t = k as f64 / steps as f64;
        let x: Vec<f64> = from.iter().zip(to).map(|(a, b)| a + t * (b - a)).collect();
        let v = f(&x).expect("reachable along the path");
        for (c, v) in cur.iter_mut().zip(v) {
            let d = angle_diff(v, *c);
            assert!(d.abs() < 0.5, "the closed form jumps along the path");
            *c += d;
        }
    }
    cur
}

/// The intersection of the circles |X − p1| = r1 and |X − p2| = r2 on the
/// side `s` (+1: left of p1 → p2).
fn circles(p1: [f64; 2], r1: f64, p2: [f64; 2], r2: f64, s: f64) -> Option<[f64; 2]> {
    let (dx, dy) = (p2[0] - p1[0], p2[1] - p1[1]);
    let d = dx.hypot(dy);
    let x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    let h2 = r1 * r1 - x * x;
    if h2 < 0.0 {
        return None;
    }
    let (ux, uy, h) = (dx / d, dy / d, h2.sqrt());
    Some([p1[0] + x * ux - s * h * uy, p1[1] + x * uy + s * h * ux])
}

/// Sweeps of `eval --set` from home over `targets` (active values) against
/// the continuous closed form of home's mode: every passive joint equal to
/// it to 1e-8, i.e. on home's mode and on the path (no 2π jump).
fn sweep(
    m: &Mechanism,
    closed: &dyn Fn(&[f64]) -> Option<Vec<f64>>,
    targets: &[Vec<f64>],
) -> usize {
    let home = eval_from(m, &[], &[]);
    let active: Vec<usize> = (0..m.joints.len())
        .filter(|&i| m.joints[i].actuated)
        .collect();
    let passive: Vec<usize> = (0..m.joints.len())
        .filter(|&i| !m.joints[i].actuated)
        .collect();
    let home_active: Vec<f64> = active.iter().map(|&i| home.q[i]).collect();
    let home_passive: Vec<f64> = passive.iter().map(|&i| home.q[i]).collect();
    let at_home = closed(&home_active).expect("home reachable");
    for (c, h) in at_home.iter().zip(&home_passive) {
        assert!(
            angle_diff(*c, *h).abs() < 1e-9,
            "closed form is not home's mode: {at_home:?} vs {home_passive:?}"
        );
    }
    let mut checked = 0;
    for t in targets {
        let sets: Vec<(&str, f64)> = active
            .iter()
            .zip(t)
            .map(|(&i, &v)| (m.joints[i].name.as_str(), v))
            .collect();
        let e = eval_from(m, &sets, &[]);
        assert!(e.solved, "{}: {t:?}: {:?}", m.name, e.error);
        assert!(e.residual < 1e-10);
        let want = continuous(closed, &home_active, t, &home_passive);
        for (k, &p) in passive.iter().enumerate() {
            assert!(
                (e.q[p] - want[k]).abs() < 1e-8,
                "{}: at {t:?}, {} = {} but home's mode continued gives {}",
                m.name,
                m.joints[p].name,
                e.q[p],
                want[k]
            );
        }
        checked += 1;
    }
    checked
}

// ---------------------------------------------------------------- Watt II

const WATT: (f64, f64, f64, f64, f64, f64, f64, f64, [f64; 2]) =
    (0.6, 2.0, 1.6, 2.0, 1.0, -0.6, 1.5, 1.2, [3.0, 1.2]);

/// (tb, t2, te, tg) of the mode (s1, s2) at crank angle t1.
fn watt_closed(t1: f64, s1: f64, s2: f64) -> Option<Vec<f64>> {
    let (a, b, c, dx, e, beta, f, g, gp) = WATT;
    let bp = [a * t1.cos(), a * t1.sin()];
    let cp = circles(bp, b, [dx, 0.0], c, s1)?;
    let t2 = cp[1].atan2(cp[0] - dx);
    let ep = [dx + e * (t2 + beta).cos(), e * (t2 + beta).sin()];
    let fp = circles(ep, f, gp, g, s2)?;
    let tb = (cp[1] - bp[1]).atan2(cp[0] - bp[0]) - t1;
    let te = (fp[1] - ep[1]).atan2(fp[0] - ep[0]) - (t2 + beta);
    let tg = (fp[1] - gp[1]).atan2(fp[0] - gp[0]);
    Some(vec![tb, t2, te, tg])
}

#[test]
fn watt_ii_every_crank_angle_stays_on_homes_mode() {
    let m = fixture("watt_ii_six_bar");
    // Home is on the mode (+, +); the crank turns fully, so the sweep goes
    // more than a turn each way (all four modes exist at every angle).
    let targets: Vec<Vec<f64>> = (-24..=24).map(|k| vec![1.0 + 0.3 * k as f64]).collect();
    let n = sweep(&m, &|x| watt_closed(x[0], 1.0, 1.0), &targets);
    assert_eq!(n, 49);
}

/// The four assembly modes of the Watt II at `t1`, as full θ.
fn watt_modes(t1: f64) -> Vec<[f64; 5]> {
    let mut out = Vec::new();
    for s1 in [1.0, -1.0] {
        for s2 in [1.0, -1.0] {
            let p = watt_closed(t1, s1, s2).unwrap();
            out.push([t1, p[0], p[1], p[2], p[3]]);
        }
    }
    out
}

/// Which of `modes` (full θ) `q` is, by its joints other than `ignored`
/// modulo 2π.
fn mode_of<const N: usize>(q: &[f64; N], modes: &[[f64; N]], ignored: &[usize]) -> Option<usize> {
    modes.iter().position(|m| {
        (0..N)
            .filter(|i| !ignored.contains(i))
            .all(|i| angle_diff(q[i], m[i]).abs() < 1e-7)
    })
}

/// The signs of the two loops' blocks of J_cp (rows 0–1 × tb, t2 and rows
/// 2–3 × te, tg, by hand from the chains): each is one dyad's mode.
fn watt_loop_signs(q: &[f64; 5]) -> [f64; 2] {
    let j = watt_ii_six_bar::partitions(q).jcp;
    let d1 = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let d2 = j[2][2] * j[3][3] - j[2][3] * j[3][2];
    [d1.signum(), d2.signum()]
}

/// Generated `solve_closure` from warm starts on every mode at nearby and
/// far crank angles, with the default step clamp and without it: a success
/// is on the mode whose loop signs are those where Newton starts (the new
/// crank angle, the warm start's passive joints), also when both loops would
/// flip together (det J_cp keeps its sign then); the rest is reported as
/// `BranchChanged`. Returns (successes, reported, successes that would have
/// been silent changes with one det J_cp sign).
fn watt_generated_warm_starts() -> (usize, usize, usize) {
    use watt_ii_six_bar as w;
    let (mut ok, mut reported, mut both_flipped) = (0, 0, 0);
    let [_, unclamped] = both_options();
    for options in both_options() {
        for (tw, t1, wp, start) in watt_warm_starts() {
            if let Some(s) = solved(w::solve_closure(&[t1], &wp, &options), &mut reported) {
                let q = w::joints(&[t1], &s);
                assert_eq!(
                    watt_loop_signs(&q),
                    start,
                    "silent change of mode at {tw} -> {t1}"
                );
                for k in 0..4 {
                    assert!((s[k] - wp[k]).abs() <= PI + 1e-12, "multi-turn");
                }
                let modes = watt_modes(t1);
                assert!(mode_of(&q, &modes, &[0]).is_some(), "not a mode");
                let home = watt_ii_six_bar::home::<f64>();
                assert_eq!(
                    watt_loop_signs(&q),
                    watt_loop_signs(&home),
                    "not home's mode"
                );
                ok += 1;
            }
        }
    }
    // The same solves with J_cp as one block: the successes that change both
    // loops' modes at once (the product's sign is kept) are what the blocks add.
    let one_block = mechgen_runtime::PassiveJoints::<4, 4>::revolute(w::PASSIVE_JOINTS.revolute);
    for (_, t1, wp, start) in watt_warm_starts() {
        let r = mechgen_runtime::solve_closure(
            |p: &[f64; 4]| w::residual_and_passive_jacobian(&w::joints(&[t1], p)),
            &wp,
            &one_block,
            &unclamped,
        );
        if let Ok(s) = r {
            if watt_loop_signs(&w::joints(&[t1], &s.passive)) != start {
                both_flipped += 1;
            }
        }
    }
    (ok, reported, both_flipped)
}

/// The warm starts of the Watt II test: every mode at 24 crank angles tw,
/// moved to t1 = tw + dt; (tw, t1, warm passive joints, their loop signs at t1).
fn watt_warm_starts() -> Vec<(f64, f64, [f64; 4], [f64; 2])> {
    use watt_ii_six_bar as w;
    let mut out = Vec::new();
    for i in 0..24 {
        let tw = i as f64 * PI / 12.0;
        for warm in watt_modes(tw) {
            for dt in [0.2, 0.8, 1.6, 2.5, -0.8, -2.5] {
                let t1 = tw + dt;
                let (_, wp) = w::split(&warm);
                out.push((tw, t1, wp, watt_loop_signs(&w::joints(&[t1], &wp))));
            }
        }
    }
    out
}

#[test]
fn watt_ii_generated_solve_reports_a_change_of_mode() {
    // The generator found the two loops as two blocks of J_cp.
    assert_eq!(watt_ii_six_bar::PASSIVE_JOINTS.column_block, [0, 0, 1, 1]);
    assert_eq!(watt_ii_six_bar::PASSIVE_JOINTS.row_block, [0, 0, 1, 1]);
    let (ok, reported, both_flipped) = watt_generated_warm_starts();
    println!(
        "watt II: {ok} solved, {reported} reported; with one block {both_flipped} would be silent"
    );
    // Only home's mode succeeds (the generated solve checks BRANCH, so warm
    // starts on the other three modes are reported too).
    assert!(ok > 0 && reported > 3 * ok / 2, "{ok} {reported}");
}

// ---------------------------------------------------------------- RSSR

const RSSR: (f64, f64, f64, [f64; 3]) = (0.4, 0.7, 1.3, [0.3, 0.2, 1.2]);

/// (u_x, u_y, t2) of mode `s` at crank angle t1 (Paden–Kahan 3 for t2:
/// |C(t2) − B| = l is P cos t2 + Q sin t2 = K).
fn rssr_closed(t1: f64, s: f64) -> Option<Vec<f64>> {
    let (r1, r2, l, d) = RSSR;
    let (u, v) = ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0]); // the rocker's plane (Ry(π/2))
    let b = [r1 * t1.cos(), r1 * t1.sin(), 0.0];
    let db: Vec<f64> = (0..3).map(|i| d[i] - b[i]).collect();
    let dot = |x: &[f64], y: &[f64]| -> f64 { x.iter().zip(y).map(|(a, b)| a * b).sum() };
    let (p, q) = (2.0 * r2 * dot(&db, &u), 2.0 * r2 * dot(&db, &v));
    let k = l * l - dot(&db, &db) - r2 * r2;
    let m = k / p.hypot(q);
    if m.abs() > 1.0 {
        return None;
    }
    let t2 = q.atan2(p) + s * m.acos();
    let c: Vec<f64> = (0..3)
        .map(|i| d[i] + r2 * (t2.cos() * u[i] + t2.sin() * v[i]))
        .collect();
    // The coupler in the crank frame: Rx(a) Ry(b) z = (sin b, −sin a cos b, cos a cos b).
    let dir: Vec<f64> = (0..3).map(|i| (c[i] - b[i]) / l).collect();
    let (st, ct) = t1.sin_cos();
    let local = [
        ct * dir[0] + st * dir[1],
        -st * dir[0] + ct * dir[1],
        dir[2],
    ];
    Some(vec![(-local[1]).atan2(local[2]), local[0].asin(), t2])
}

#[test]
fn rssr_every_crank_angle_stays_on_homes_mode() {
    let m = fixture("rssr_linkage");
    let targets: Vec<Vec<f64>> = (-24..=24).map(|k| vec![0.5 + 0.3 * k as f64]).collect();
    assert_eq!(sweep(&m, &|x| rssr_closed(x[0], 1.0), &targets), 49);
}

#[test]
fn rssr_generated_solve_reports_a_change_of_mode() {
    use rssr_linkage as g;
    let det = |q: &[f64; 4]| determinant(&g::partitions(q).jcp);
    let full = |t1: f64, s: f64| -> [f64; 4] {
        let p = rssr_closed(t1, s).unwrap();
        [t1, p[0], p[1], p[2]]
    };
    let (mut ok, mut reported, mut unclamped_silent) = (0, 0, 0);
    for i in 0..24 {
        let tw = i as f64 * PI / 12.0;
        for s in [1.0, -1.0] {
            let warm = full(tw, s);
            // Opposite det signs on the two modes: the invariant tells them apart.
            assert!(det(&warm) * det(&full(tw, -s)) < 0.0);
            for dt in [0.3, 1.0, 2.0, 3.0, -1.0, -2.0] {
                let t1 = tw + dt;
                let (_, wp) = g::split(&warm);
                let modes = [full(t1, 1.0), full(t1, -1.0)];
                // The mode whose det J_cp has the sign where Newton starts.
                let start = det(&g::joints(&[t1], &wp));
                let expected = if det(&modes[0]) * start > 0.0 { 0 } else { 1 };
                for options in both_options() {
                    if let Some(sol) = solved(g::solve_closure(&[t1], &wp, &options), &mut reported)
                    {
                        let q = g::joints(&[t1], &sol);
                        // By the rocker angle t2: the mode of the linkage. (Without the
                        // step clamp Newton may also land on the universal joint's other
                        // coordinates of the same configuration, (u_x + π, π − u_y).)
                        let mode = mode_of(&q, &modes, &[0, 1, 2])
                            .unwrap_or_else(|| panic!("{tw} -> {t1}: {q:?} is not {modes:?}"));
                        if options.max_step.is_finite() {
                            assert_eq!(mode, expected, "silent change of mode at {tw} -> {t1}");
                        } else {
                            // Unclamped, one jump may cross the mode boundary and the
                            // universal joint's lock (u_y = ±π/2) at once: det J_cp
                            // then keeps its sign. Only the invariant is promised.
                            assert!(det(&q) * start > 0.0);
                            if mode != expected {
                                unclamped_silent += 1;
                            }
                        }
                        ok += 1;
                    }
                }
            }
        }
    }
    println!("rssr: {ok} solved, {reported} reported, {unclamped_silent} changes unseen without the step clamp");
    assert!(ok > 300 && reported > 0, "{ok} {reported}");
}

// ---------------------------------------------------------------- Delta

const DELTA: (f64, f64, f64) = (0.15, 0.25, 0.5); // rb − rp, la, lb

/// The elbow of leg i (0-based) at arm angle θ.
fn elbow(i: usize, theta: f64) -> [f64; 3] {
    let (r, la, _) = DELTA;
    let phi = i as f64 * 2.0 * PI / 3.0;
    let x = r + la * theta.cos();
    [x * phi.cos(), x * phi.sin(), -la * theta.sin()]
}

/// The platform centre: the lower (`below`) or upper intersection of the
/// spheres |P − E_i| = lb.
fn delta_platform(theta: &[f64], below: bool) -> Option<[f64; 3]> {
    use nalgebra::{Matrix3, Vector3};
    let lb = DELTA.2;
    let e: Vec<Vector3<f64>> = (0..3).map(|i| Vector3::from(elbow(i, theta[i]))).collect();
    let n = (e[1] - e[0]).cross(&(e[2] - e[0]));
    // 2 (E_j − E_1)·P = |E_j|² − |E_1|², and n·P = n·E_1: a point of the line.
    let a = Matrix3::from_rows(&[
        (2.0 * (e[1] - e[0])).transpose(),
        (2.0 * (e[2] - e[0])).transpose(),
        n.transpose(),
    ]);
    let rhs = Vector3::new(
        e[1].norm_squared() - e[0].norm_squared(),
        e[2].norm_squared() - e[0].norm_squared(),
        n.dot(&e[0]),
    );
    let p0 = a.lu().solve(&rhs)?;
    // |p0 + t n − E_1|² = lb²
    let w = p0 - e[0];
    let (qa, qb, qc) = (
        n.norm_squared(),
        2.0 * n.dot(&w),
        w.norm_squared() - lb * lb,
    );
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return None;
    }
    let ts = [
        (-qb - disc.sqrt()) / (2.0 * qa),
        (-qb + disc.sqrt()) / (2.0 * qa),
    ];
    let ps: Vec<Vector3<f64>> = ts.iter().map(|&t| p0 + t * n).collect();
    let p = if (ps[0].z < ps[1].z) == below {
        ps[0]
    } else {
        ps[1]
    };
    Some([p.x, p.y, p.z])
}

/// (u_i_x, u_i_y) of every leg for the platform centre `p`:
/// the forearm in the arm frame is −(sin b, −sin a cos b, cos a cos b).
fn delta_closed(theta: &[f64], below: bool) -> Option<Vec<f64>> {
    let p = delta_platform(theta, below)?;
    let lb = DELTA.2;
    let mut out = Vec::new();
    for i in 0..3 {
        let e = elbow(i, theta[i]);
        let phi = i as f64 * 2.0 * PI / 3.0;
        let d: Vec<f64> = (0..3).map(|k| (p[k] - e[k]) / lb).collect();
        let (sp, cp) = phi.sin_cos();
        let leg = [cp * d[0] + sp * d[1], -sp * d[0] + cp * d[1], d[2]];
        let (st, ct) = theta[i].sin_cos();
        // Ry(θ)ᵀ leg
        let arm = [ct * leg[0] - st * leg[2], leg[1], st * leg[0] + ct * leg[2]];
        out.push(arm[1].atan2(-arm[2]));
        out.push((-arm[0]).asin());
    }
    Some(out)
}

#[test]
fn delta_every_target_stays_on_homes_mode() {
    let m = fixture("clavel_delta");
    let values = [-0.3, 0.3, 0.9];
    let mut targets = Vec::new();
    for &a in &values {
        for &b in &values {
            for &c in &values {
                targets.push(vec![a, b, c]);
            }
        }
    }
    // The other mode (platform above the elbows) exists at every target:
    // the mode is a real choice there.
    for t in &targets {
        assert!(delta_closed(t, false).is_some());
    }
    assert_eq!(sweep(&m, &|x| delta_closed(x, true), &targets), 27);
}

#[test]
fn delta_generated_solve_reports_a_change_of_mode() {
    use clavel_delta as g;
    let full = |t: &[f64; 3], below: bool| -> [f64; 9] {
        let p = delta_closed(t, below).unwrap();
        [t[0], p[0], p[1], t[1], p[2], p[3], t[2], p[4], p[5]]
    };
    let det = |q: &[f64; 9]| determinant(&g::partitions(q).jcp);
    let mut rng = mechgen_test_support::Rng::new(11);
    let (mut ok, mut reported) = (0, 0);
    for _ in 0..200 {
        let tw = [
            rng.range(-0.3, 0.9),
            rng.range(-0.3, 0.9),
            rng.range(-0.3, 0.9),
        ];
        let t = [
            rng.range(-0.3, 0.9),
            rng.range(-0.3, 0.9),
            rng.range(-0.3, 0.9),
        ];
        for below in [true, false] {
            let warm = full(&tw, below);
            let (_, wp) = g::split(&warm);
            let modes = [full(&t, true), full(&t, false)];
            assert!(
                det(&modes[0]) * det(&modes[1]) < 0.0,
                "the modes have opposite det J_cp signs"
            );
            let start = det(&g::joints(&t, &wp));
            let expected = if det(&modes[0]) * start > 0.0 { 0 } else { 1 };
            for options in both_options() {
                if let Some(sol) = solved(g::solve_closure(&t, &wp, &options), &mut reported) {
                    let q = g::joints(&t, &sol);
                    // On the mode of det J_cp's sign where Newton starts (the
                    // other parameterisation of a universal joint, a + π and
                    // π − b, would not match).
                    let mode = mode_of(&q, &modes, &[0, 3, 6]);
                    assert_eq!(
                        mode,
                        Some(expected),
                        "silent change of mode {tw:?} -> {t:?}: {q:?}"
                    );
                    ok += 1;
                }
            }
        }
    }
    println!("delta: {ok} solved, {reported} reported");
    assert!(ok > 400, "{ok}");
    assert!(reported > 0, "no warm start crossed to another mode");
}

// ---------------------------------------------------------------- four-bar

/// The four-bar (mechanisms/four_bar.yaml) at θ1: (θ2, θ3, θ4) of the mode
/// `s`; J4 is where the circle |J4 − J3| = l3 meets |J4 − A2| = l2.
fn four_bar_closed(t1: f64, s: f64) -> Option<Vec<f64>> {
    let (l0, l1, l2, l3) = (1.0, 1.2, 1.4, 0.6);
    let j3 = [-l0 / 2.0 + l1 * t1.cos(), l1 * t1.sin()];
    let a2 = [l0 / 2.0, 0.0];
    let j4 = circles(j3, l3, a2, l2, s)?;
    let phi = (j4[1] - j3[1]).atan2(j4[0] - j3[0]);
    let t2 = (j4[1] - a2[1]).atan2(j4[0] - a2[0]);
    Some(vec![t2, phi - t1, phi - t2])
}

#[test]
fn four_bar_mirror_warm_start_is_reported() {
    use mechanisms::four_bar as g;
    let det = |q: &[f64; 4]| determinant(&g::partitions(q).jcp);
    let full = |t1: f64, s: f64| -> [f64; 4] {
        let p = four_bar_closed(t1, s).unwrap();
        [t1, p[0], p[1], p[2]]
    };
    let home = g::home::<f64>();
    let home_mode = mode_of(&home, &[full(1.5, 1.0), full(1.5, -1.0)], &[0]).expect("a mode");
    let s_home = if home_mode == 0 { 1.0 } else { -1.0 };
    let (mut ok, mut reported) = (0, 0);
    for i in 0..=20 {
        let tw = 0.75 + 1.5 * i as f64 / 20.0;
        for s in [s_home, -s_home] {
            let warm = full(tw, s);
            assert!(det(&warm) * det(&full(tw, -s)) < 0.0);
            for j in 0..=20 {
                let t1 = 0.75 + 1.5 * j as f64 / 20.0;
                let (_, wp) = g::split(&warm);
                let modes = [full(t1, s), full(t1, -s)];
                let start = det(&g::joints(&[t1], &wp));
                let expected = if det(&modes[0]) * start > 0.0 { 0 } else { 1 };
                for options in both_options() {
                    if let Some(sol) = solved(g::solve_closure(&[t1], &wp, &options), &mut reported)
                    {
                        let q = g::joints(&[t1], &sol);
                        let mode = mode_of(&q, &modes, &[0]);
                        assert_eq!(
                            mode,
                            Some(expected),
                            "silent change of mode at {tw} -> {t1}"
                        );
                        // And on home's mode: the generated solve checks BRANCH.
                        let home_index = if s == s_home { 0 } else { 1 };
                        assert_eq!(mode, Some(home_index), "solved on the other mode");
                        ok += 1;
                    }
                }
            }
        }
    }
    println!("four-bar: {ok} solved, {reported} reported");
    // Every warm start on the other mode is reported (BRANCH): about half.
    assert!(ok > 300 && reported > 1000, "{ok} {reported}");
}

#[test]
fn four_bar_eval_sweep_and_the_same_residual_in_message_and_json() {
    let m: Mechanism =
        mechgen::load_mechanism(&mechgen_test_support::yaml_path("four_bar")).unwrap();
    let targets: Vec<Vec<f64>> = (0..=30)
        .map(|k| vec![0.73 + (2.27 - 0.73) * k as f64 / 30.0])
        .collect();
    let home = mechanisms::four_bar::home::<f64>();
    let s = mode_of(
        &home,
        &[
            {
                let p = four_bar_closed(1.5, 1.0).unwrap();
                [1.5, p[0], p[1], p[2]]
            },
            {
                let p = four_bar_closed(1.5, -1.0).unwrap();
                [1.5, p[0], p[1], p[2]]
            },
        ],
        &[0],
    )
    .map(|k| if k == 0 { 1.0 } else { -1.0 })
    .unwrap();
    assert_eq!(sweep(&m, &|x| four_bar_closed(x[0], s), &targets), 31);
    // Beyond the toggle θ1 = 2.278381: the path stops there, and the message
    // quotes the residual of the configuration the JSON shows.
    let e = eval_from(&m, &[("theta1", 2.6)], &[]);
    assert!(!e.solved);
    let msg = e.error.unwrap();
    assert!(
        msg.contains(&format!("residual {:.3e}", e.residual)),
        "{msg} vs {}",
        e.residual
    );
    assert!(msg.contains("actuator singularity"), "{msg}");
    assert!((e.q[0] - 2.278381).abs() < 1e-4, "{:?}", e.q);
    // --from on the mirror mode: followed there, not back to home's mode.
    let mirror = four_bar_closed(1.5, -s).unwrap();
    let e = eval_from(
        &m,
        &[("theta1", 2.0)],
        &[
            ("theta2", mirror[0] + 0.01),
            ("theta3", mirror[1] - 0.01),
            ("theta4", mirror[2]),
        ],
    );
    assert!(e.solved, "{:?}", e.error);
    let want = continuous(&|x| four_bar_closed(x[0], -s), &[1.5], &[2.0], &mirror);
    for k in 0..3 {
        assert!((e.q[k + 1] - want[k]).abs() < 1e-8, "{:?} vs {want:?}", e.q);
    }
}

#[test]
fn check_warns_when_polishing_moves_home_to_another_mode_or_far() {
    use mechgen::analysis::home_moved;
    use mechgen::analysis::Evaluator;
    let m: Mechanism =
        mechgen::load_mechanism(&mechgen_test_support::yaml_path("four_bar")).unwrap();
    let ev = Evaluator::new(&m).unwrap();
    let full = |s: f64| -> Vec<f64> {
        let p = four_bar_closed(1.5, s).unwrap();
        vec![1.5, p[0], p[1], p[2]]
    };
    let home = mechanisms::four_bar::home::<f64>().to_vec();
    let s = if (home[1] - full(1.0)[1]).abs() < 1e-9 {
        1.0
    } else {
        -1.0
    };
    // Written on the mirror mode, polished onto home's: another mode.
    let w = home_moved(&ev, &m, &full(-s), &full(s)).expect("a warning");
    assert!(w.contains("another assembly mode"), "{w}");
    // Written close to the polished home: nothing to say.
    let mut near = full(s);
    near[2] += 1e-4;
    assert_eq!(home_moved(&ev, &m, &near, &full(s)), None);
    // The file of mechanisms/ itself: its written home is within 1e-4.
    let report = mechgen_cli::cli::check::analyse(&m).unwrap();
    assert_eq!(report.home_warning, None);
    assert!(report.text().lines().next().unwrap().ends_with(" ok"));
    // A file whose written home is 2.1 rad from where polishing takes it.
    let far = mechgen::load_mechanism(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/four_bar_far_home.yaml"),
    )
    .unwrap();
    let report = mechgen_cli::cli::check::analyse(&far).unwrap();
    let w = report.home_warning.clone().expect("a warning");
    assert!(w.contains("moved `theta4` by 2.142e0"), "{w}");
    let text = report.text();
    assert!(
        text.lines().next().unwrap().ends_with("ok, with a warning"),
        "{text}"
    );
    assert!(text.contains(&format!("warning: {w}")));
    assert_eq!(
        field(
            &report.json(mechgen_cli::cli::json::Json::Arr(Vec::new())),
            "home_warning"
        ),
        &Json::Str(w),
        "the JSON carries the same warning"
    );
}
