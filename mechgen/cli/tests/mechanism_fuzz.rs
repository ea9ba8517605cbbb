//! Fuzzing past the front end: random *valid* mechanisms, written as YAML text,
//! pushed through the front end, `check`'s analysis and lints, `generate` and
//! the interpreter (`eval`). Chains of revolute, prismatic, universal and
//! spherical joints with random offsets and rotations, in planar and spatial
//! space; closures between random groups of chains, closed at home by
//! construction (a closing offset computed with the interpreter); some
//! degenerate on purpose: zero lengths, parallel axes, coincident points,
//! `z_along` straight down, shared joints, too many passive joints.
//!
//! Every case must: be accepted by the front end; never panic; finish within
//! [`CASE_TIME`]; and when `check` or `generate` refuses it, say where
//! (`file:line:column`). `generate` must refuse exactly what `check` refuses.
//!
//! Seeded and reproducible: `MECHGEN_FUZZ_SEED` (the first case's seed) and
//! `MECHGEN_FUZZ_MECHANISMS` (how many; default [`DEFAULT_CASES`], which CI
//! runs). A failure prints the seed of the failing case: rerun it alone with
//! `MECHGEN_FUZZ_SEED=<seed> MECHGEN_FUZZ_MECHANISMS=1`. The long run:
//! `MECHGEN_FUZZ_MECHANISMS=100000 cargo test --release -p mechgen --test mechanism_fuzz -- --nocapture`.

use std::f64::consts::{PI, TAU};
use std::fmt::Write;
use std::panic;
use std::sync::{mpsc, Mutex};
use std::time::{Duration, Instant};

use mechgen::analysis;
use mechgen::analysis::Evaluator;
use mechgen::model::Mechanism;
use mechgen::parse_mechanism;

use mechgen_test_support::Rng;

const DEFAULT_CASES: usize = 100;
/// The longest one case may take (debug build, shared machine) before it
/// counts as a hang.
const CASE_TIME: Duration = Duration::from_secs(60);
const SOURCE: &str = "fuzz.yaml";

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Revolute,
    Prismatic,
    Universal,
    Spherical,
}

struct JointDecl {
    name: String,
    kind: Kind,
    axis: Option<String>,
    actuated: bool,
    /// Home values, one per scalar joint.
    home: Vec<f64>,
    limits: Option<(f64, f64)>,
}

impl JointDecl {
    fn scalars(&self) -> usize {
        match self.kind {
            Kind::Universal => 2,
            Kind::Spherical => 3,
            _ => 1,
        }
    }
}

/// A random mechanism under construction.
struct Case {
    spatial: bool,
    params: Vec<(String, f64)>,
    joints: Vec<JointDecl>,
    /// Chain name and its element lines (YAML flow mappings).
    chains: Vec<(String, Vec<String>)>,
    /// Groups of chain indices; the first is the reference.
    closures: Vec<(Vec<usize>, bool)>,
    end_effector: usize,
    task: Vec<&'static str>,
}

fn num(rng: &mut Rng, lo: f64, hi: f64) -> String {
    format!("{:.3}", rng.range(lo, hi))
}

/// A length: a number, zero (coincident points), or a parameter expression.
fn length(rng: &mut Rng, case: &Case) -> String {
    match rng.below(10) {
        0 => "0".into(),
        1 | 2 if !case.params.is_empty() => {
            let p = &rng.pick(&case.params).0;
            match rng.below(3) {
                0 => p.clone(),
                1 => format!("-{p} / 2"),
                _ => format!("2 * {p}"),
            }
        }
        _ => num(rng, -1.5, 1.5),
    }
}

fn angle(rng: &mut Rng) -> String {
    match rng.below(6) {
        0 => format!("pi / {}", 1 + rng.below(6)),
        1 => format!("deg({})", rng.below(361) as i64 - 180),
        2 => "0".into(),
        _ => num(rng, -3.1, 3.1),
    }
}

fn vector(rng: &mut Rng, case: &Case, n: usize) -> String {
    let items: Vec<String> = (0..n).map(|_| length(rng, case)).collect();
    format!("[{}]", items.join(", "))
}

fn spatial_rotation(rng: &mut Rng) -> String {
    match rng.below(5) {
        0 => format!(
            "{{ rpy: [{}, {}, {}] }}",
            angle(rng),
            angle(rng),
            angle(rng)
        ),
        1 => format!(
            "{{ axis: {}, angle: {} }}",
            rng.pick(&["x", "y", "z"]),
            angle(rng)
        ),
        2 => format!(
            "{{ axis: [{}, {}, {}], angle: {} }}",
            num(rng, -1.0, 1.0),
            num(rng, -1.0, 1.0),
            num(rng, 0.1, 1.0),
            angle(rng)
        ),
        // straight down: the smallest rotation is not unique
        3 => "{ z_along: [0, 0, -1] }".into(),
        _ => format!(
            "{{ z_along: [{}, {}, {}] }}",
            num(rng, -1.0, 1.0),
            num(rng, -1.0, 1.0),
            num(rng, 0.1, 1.0)
        ),
    }
}

/// One non-joint element.
fn offset(rng: &mut Rng, case: &Case) -> String {
    if case.spatial {
        match rng.below(4) {
            0 => format!("{{ rotate: {} }}", spatial_rotation(rng)),
            1 => format!(
                "{{ origin: {{ xyz: {}, rpy: [{}, {}, {}] }} }}",
                vector(rng, case, 3),
                angle(rng),
                angle(rng),
                angle(rng)
            ),
            _ => format!("{{ translate: {} }}", vector(rng, case, 3)),
        }
    } else if rng.chance(0.3) {
        format!("{{ rotate: {} }}", angle(rng))
    } else {
        format!("{{ translate: {} }}", vector(rng, case, 2))
    }
}

fn new_joint(rng: &mut Rng, case: &Case, name: String) -> JointDecl {
    let kind = match (case.spatial, rng.below(10)) {
        (true, 0) => Kind::Universal,
        (true, 1) => Kind::Spherical,
        (_, 2..=4) => Kind::Prismatic,
        _ => Kind::Revolute,
    };
    let axis = match kind {
        Kind::Prismatic if !case.spatial => match rng.below(3) {
            0 => None,
            1 => Some("y".into()),
            _ => Some(format!(
                "[{}, {}, 0]",
                num(rng, -1.0, 1.0),
                num(rng, 0.1, 1.0)
            )),
        },
        Kind::Revolute | Kind::Prismatic if case.spatial => match rng.below(4) {
            // parallel axes, often
            0 | 1 => None,
            2 => Some(rng.pick(&["x", "y"]).to_string()),
            _ => Some(format!(
                "[{}, {}, {}]",
                num(rng, -1.0, 1.0),
                num(rng, -1.0, 1.0),
                num(rng, 0.1, 1.0)
            )),
        },
        _ => None,
    };
    let n = match kind {
        Kind::Universal => 2,
        Kind::Spherical => 3,
        _ => 1,
    };
    let home: Vec<f64> = (0..n)
        .map(|_| match kind {
            Kind::Prismatic => rng.range(0.0, 1.0),
            _ if rng.chance(0.1) => 0.0,
            _ => rng.range(-1.2, 1.2),
        })
        .map(|v| (v * 1000.0).round() / 1000.0)
        .collect();
    let limits = (n == 1 && rng.chance(0.3)).then(|| (home[0] - 1.0, home[0] + 1.5));
    JointDecl {
        name,
        kind,
        axis,
        actuated: true,
        home,
        limits,
    }
}

fn random_case(rng: &mut Rng) -> Case {
    let spatial = rng.chance(0.5);
    let mut case = Case {
        spatial,
        params: Vec::new(),
        joints: Vec::new(),
        chains: Vec::new(),
        closures: Vec::new(),
        end_effector: 0,
        task: Vec::new(),
    };
    for k in 0..rng.below(3) {
        let v = (rng.range(0.1, 1.5) * 1000.0).round() / 1000.0;
        case.params.push((format!("l{}", k + 1), v));
    }
    let n_chains = 1 + rng.below(4);
    // closures: disjoint groups of two or more chains
    let mut order: Vec<usize> = (0..n_chains).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut rest = &order[..];
    while rest.len() >= 2 && rng.chance(0.8) {
        let size = (2 + rng.below(2)).min(rest.len());
        let constrain_pose = rng.chance(0.6);
        case.closures.push((rest[..size].to_vec(), constrain_pose));
        rest = &rest[size..];
    }
    let fixed: Vec<usize> = case
        .closures
        .iter()
        .flat_map(|(g, _)| g[1..].iter().copied())
        .collect();
    for c in 0..n_chains {
        let mut lines = Vec::new();
        let mut own: Vec<usize> = Vec::new();
        // a tree: include an earlier chain that is not closed by construction
        if c > 0 && rng.chance(0.2) {
            let j = rng.below(c);
            if !fixed.contains(&j) {
                lines.push(format!("{{ include: {} }}", case.chains[j].0));
                own.extend(chain_joints(&case, j));
            }
        }
        for _ in 0..1 + rng.below(4) {
            for _ in 0..rng.below(3) {
                lines.push(offset(rng, &case));
            }
            // a joint of another chain, not as a common prefix (legal, linted)
            let shared = (0..case.joints.len()).find(|i| !own.contains(i));
            let j = match shared {
                Some(i) if rng.chance(0.05) => i,
                _ => {
                    let name = format!("j{}", case.joints.len() + 1);
                    let d = new_joint(rng, &case, name);
                    case.joints.push(d);
                    case.joints.len() - 1
                }
            };
            own.push(j);
            lines.push(format!("{{ joint: {} }}", case.joints[j].name));
        }
        if rng.chance(0.7) {
            lines.push(offset(rng, &case));
        }
        case.chains.push((format!("c{}", c + 1), lines));
    }
    // passive joints: usually no more than the constraint equations
    let per_chain = |pose: bool| match (spatial, pose) {
        (false, true) => 3,
        (false, false) => 2,
        (true, true) => 6,
        (true, false) => 3,
    };
    let r: usize = case
        .closures
        .iter()
        .map(|(g, pose)| per_chain(*pose) * (g.len() - 1))
        .sum();
    let budget = if rng.chance(0.05) { r + 2 } else { r };
    let mut passive = 0;
    let mut idx: Vec<usize> = (0..case.joints.len()).collect();
    for i in (1..idx.len()).rev() {
        idx.swap(i, rng.below(i + 1));
    }
    for i in idx {
        let s = case.joints[i].scalars();
        if passive + s <= budget && rng.chance(0.8) {
            case.joints[i].actuated = false;
            passive += s;
        }
    }
    if case.joints.iter().all(|j| !j.actuated) {
        case.joints[0].actuated = true;
    }
    case.end_effector = rng.below(n_chains);
    let names: &[&'static str] = if spatial {
        &["x", "y", "z", "rx", "ry", "rz"]
    } else {
        &["x", "y", "phi"]
    };
    case.task = names.iter().copied().filter(|_| rng.chance(0.6)).collect();
    case
}

/// Joint indices of chain `c`, includes followed.
fn chain_joints(case: &Case, c: usize) -> Vec<usize> {
    let mut out = Vec::new();
    for line in &case.chains[c].1 {
        if let Some(inc) = line.strip_prefix("{ include: ") {
            let name = inc.trim_end_matches(" }");
            if let Some(j) = case.chains.iter().position(|(n, _)| n == name) {
                out.extend(chain_joints(case, j));
            }
        } else if let Some(j) = line.strip_prefix("{ joint: ") {
            let name = j.trim_end_matches(" }");
            out.extend(case.joints.iter().position(|d| d.name == name));
        }
    }
    out
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

impl Case {
    fn yaml(&self, with_closures: bool, home_noise: &[f64]) -> String {
        let mut s = String::new();
        let space = if self.spatial { "spatial" } else { "planar" };
        let _ = writeln!(s, "format: 1\nname: fuzz\nspace: {space}");
        if !self.params.is_empty() {
            s.push_str("parameters:\n");
            for (n, v) in &self.params {
                let _ = writeln!(s, "  {n}: {v}");
            }
        }
        s.push_str("joints:\n");
        let mut scalar = 0;
        for j in &self.joints {
            let kind = match j.kind {
                Kind::Revolute => "revolute",
                Kind::Prismatic => "prismatic",
                Kind::Universal => "universal",
                Kind::Spherical => "spherical",
            };
            let _ = write!(s, "  {}: {{ type: {kind}, actuated: {}", j.name, j.actuated);
            if let Some(a) = &j.axis {
                let _ = write!(s, ", axis: {a}");
            }
            if let Some((lo, hi)) = j.limits {
                let _ = write!(s, ", limits: [{lo:?}, {hi:?}]");
            }
            let home: Vec<f64> = j
                .home
                .iter()
                .enumerate()
                .map(|(k, h)| {
                    let noise = match j.actuated {
                        false => home_noise.get(scalar + k).copied().unwrap_or(0.0),
                        true => 0.0,
                    };
                    h + noise
                })
                .collect();
            scalar += j.scalars();
            if home.len() == 1 {
                let _ = writeln!(s, ", home: {:?} }}", home[0]);
            } else {
                let _ = writeln!(s, ", home: {} }}", list(&home));
            }
        }
        s.push_str("chains:\n");
        for (n, lines) in &self.chains {
            let _ = writeln!(s, "  {n}:");
            for l in lines {
                let _ = writeln!(s, "    - {l}");
            }
        }
        if with_closures && !self.closures.is_empty() {
            s.push_str("closures:\n");
            for (g, pose) in &self.closures {
                let names: Vec<&str> = g.iter().map(|&c| self.chains[c].0.as_str()).collect();
                let constrain = if *pose { "pose" } else { "position" };
                let _ = writeln!(
                    s,
                    "  - {{ chains: [{}], constrain: {constrain} }}",
                    names.join(", ")
                );
            }
        }
        let _ = writeln!(s, "end_effector: {}", self.chains[self.end_effector].0);
        if !self.task.is_empty() {
            let _ = writeln!(s, "task: [{}]", self.task.join(", "));
        }
        s
    }

    /// Appends to every non-reference chain of a closure the offset that
    /// makes its end frame coincide with the reference's at home.
    fn close_at_home(&mut self) -> Result<(), String> {
        let text = self.yaml(false, &[]);
        let m = parse_mechanism(SOURCE, &text)
            .map_err(|d| format!("the open mechanism was refused:\n{d}\n{text}"))?;
        let ev = Evaluator::new(&m).map_err(|e| e.0)?;
        let poses = ev.at(&m.home()).poses;
        for (g, _) in self.closures.clone() {
            let reference = &poses[g[0]];
            for &c in &g[1..] {
                let lines = closing(self.spatial, &poses[c], reference);
                self.chains[c].1.extend(lines);
            }
        }
        Ok(())
    }
}

/// The elements that take the end frame `from` onto `to` (flat poses:
/// planar `[x, y, phi]`, spatial `[p; rows of R]`): T_from⁻¹ T_to.
fn closing(spatial: bool, from: &[f64], to: &[f64]) -> Vec<String> {
    if !spatial {
        let (s, c) = from[2].sin_cos();
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        return vec![
            format!(
                "{{ translate: {} }}",
                list(&[c * dx + s * dy, -s * dx + c * dy])
            ),
            // planar angles close modulo 2π: the difference in (−π, π]
            format!(
                "{{ rotate: {:?} }}",
                PI - (PI - (to[2] - from[2])).rem_euclid(TAU)
            ),
        ];
    }
    let r = |p: &[f64], i: usize, j: usize| p[3 + 3 * i + j];
    let d: Vec<f64> = (0..3).map(|i| to[i] - from[i]).collect();
    // R_fromᵀ (p_to − p_from) and R_fromᵀ R_to
    let t: Vec<f64> = (0..3)
        .map(|i| (0..3).map(|k| r(from, k, i) * d[k]).sum())
        .collect();
    let mut rel = [[0.0; 3]; 3];
    for (i, row) in rel.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| r(from, k, i) * r(to, k, j)).sum();
        }
    }
    // R = Rz(y) Ry(p) Rx(r)
    let yaw = rel[1][0].atan2(rel[0][0]);
    let pitch = (-rel[2][0]).atan2(rel[0][0].hypot(rel[1][0]));
    let roll = rel[2][1].atan2(rel[2][2]);
    vec![
        format!("{{ translate: {} }}", list(&t)),
        format!("{{ rotate: {{ rpy: {} }} }}", list(&[roll, pitch, yaw])),
    ]
}

/// A refusal must say where: `fuzz.yaml:LINE:COL: error:` inside the file.
fn positioned(message: &str, text: &str) -> Result<(), String> {
    let lines = text.lines().count();
    let rest = message
        .strip_prefix(&format!("{SOURCE}:"))
        .ok_or_else(|| format!("refusal without a position: {message}"))?;
    let mut parts = rest.splitn(3, ':');
    let line: usize = parts.next().and_then(|l| l.parse().ok()).unwrap_or(0);
    let col: usize = parts.next().and_then(|c| c.parse().ok()).unwrap_or(0);
    if line == 0 || line > lines || col == 0 {
        return Err(format!(
            "refusal at {line}:{col}, outside the file: {message}"
        ));
    }
    Ok(())
}

/// What happened to one case.
#[derive(Default)]
struct Outcome {
    checked: bool,
    generated: bool,
    refused: bool,
}

/// One case, start to end; `Err` is a finding.
fn run_case(seed: u64) -> Result<Outcome, String> {
    let mut rng = Rng::new(seed | 1);
    let mut case = random_case(&mut rng);
    case.close_at_home()?;
    let noise: Vec<f64> = (0..case.joints.iter().map(JointDecl::scalars).sum())
        .map(|_| rng.range(-0.01, 0.01))
        .collect();
    let text = case.yaml(true, &noise);
    let m = parse_mechanism(SOURCE, &text)
        .map_err(|d| format!("a valid mechanism was refused by the front end:\n{d}"))?;
    let with_text = |e: String| format!("{e}\n--- input:\n{text}");
    panic::catch_unwind(panic::AssertUnwindSafe(|| back_end(&m, &text, &mut rng)))
        .unwrap_or_else(|_| Err(format!("panicked: {}", last_panic())))
        .map_err(with_text)
}

fn back_end(m: &Mechanism, text: &str, rng: &mut Rng) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let checked = mechgen_cli::cli::check::analyse(m);
    let generated = mechgen::generate(m);
    match (&checked, &generated) {
        (Ok(report), Ok(g)) => {
            let _ = (
                report.text(),
                report
                    .json(mechgen_cli::cli::json::Json::Arr(Vec::new()))
                    .to_string(),
            );
            // every angle of these files is in radians, below 2π. The
            // warnings as `mechgen check` computes them: over the written
            // joints (`report.assembly.q` is over the prepared mechanism's,
            // without the joints locked for idle motions).
            let warnings = analysis::warnings(SOURCE, text, m);
            if let Some(d) = warnings.iter().find(|d| d.message.contains("degrees")) {
                return Err(format!("a false degrees warning: {}", d.message));
            }
            if !g.source.contains("pub mod fuzz") {
                return Err("the generated source has no module `fuzz`".into());
            }
            out.checked = true;
            out.generated = true;
        }
        (Err(e), Err(_)) => {
            positioned(e, text)?;
            out.refused = true;
        }
        (Ok(_), Err(e)) => return Err(format!("check accepted, generate refused: {e}")),
        (Err(e), Ok(_)) => return Err(format!("check refused, generate accepted: {e}")),
    }
    // the interpreter: home, moved active joints, every joint as given
    let active = m.active();
    let home = m.home();
    let moved: Vec<(usize, f64)> = active
        .iter()
        .map(|&i| (i, home[i] + rng.range(-0.3, 0.3)))
        .collect();
    let all: Vec<(usize, f64)> = home.iter().copied().enumerate().collect();
    for sets in [&[][..], &moved[..], &all[..]] {
        if let Ok(e) = mechgen_cli::cli::eval::evaluate(m, sets) {
            let _ = e.json.to_string();
        }
    }
    Ok(out)
}

fn env_number(name: &str) -> Option<u64> {
    let v = std::env::var(name).ok()?;
    match v.strip_prefix("0x") {
        Some(hex) => u64::from_str_radix(hex, 16).ok(),
        None => v.parse().ok(),
    }
}

#[test]
fn random_valid_mechanisms_go_through_check_generate_and_the_interpreter() {
    let first = env_number("MECHGEN_FUZZ_SEED").unwrap_or(0x6d65_6368_6675_7a7a);
    let cases = env_number("MECHGEN_FUZZ_MECHANISMS").unwrap_or(DEFAULT_CASES as u64) as usize;
    let (tx, rx) = mpsc::channel();
    // a panic's message and place, for the report (and no backtrace per case)
    let default_hook = panic::take_hook();
    panic::set_hook(Box::new(move |info| {
        if std::thread::current().name() == Some(WORKER) {
            // RUST_BACKTRACE=1 adds where it came from
            let trace = std::backtrace::Backtrace::capture();
            *LAST_PANIC.lock().unwrap_or_else(|e| e.into_inner()) = format!("{info}\n{trace}");
        } else {
            default_hook(info);
        }
    }));
    let start = Instant::now();
    // the cases run on a worker; this thread is the watchdog
    let worker = std::thread::Builder::new().name(WORKER.into());
    let _ = worker.spawn(move || {
        for k in 0..cases as u64 {
            let seed = first.wrapping_add(k.wrapping_mul(0x9e37_79b9_7f4a_7c15));
            let r = panic::catch_unwind(|| run_case(seed))
                .unwrap_or_else(|_| Err(format!("panicked: {}", last_panic())));
            if tx.send((seed, r)).is_err() {
                return;
            }
        }
    });
    let (mut generated, mut refused) = (0usize, 0usize);
    let mut failures: Vec<String> = Vec::new();
    let mut last_seed = first;
    for k in 0..cases {
        match rx.recv_timeout(CASE_TIME) {
            Ok((seed, r)) => {
                last_seed = seed;
                match r {
                    Ok(o) => {
                        generated += usize::from(o.generated && o.checked);
                        refused += usize::from(o.refused);
                    }
                    Err(e) => {
                        failures.push(format!("case seed {seed:#x}: {e}"));
                        if failures.len() >= 3 {
                            break;
                        }
                    }
                }
            }
            Err(_) => {
                let next = last_seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let seed = if k == 0 { first } else { next };
                failures.push(format!(
                    "case seed {seed:#x}: no answer within {CASE_TIME:?} (a hang)"
                ));
                break;
            }
        }
        if (k + 1) % 1000 == 0 {
            eprintln!(
                "{} cases, {generated} generated, {refused} refused, {:.1} s",
                k + 1,
                start.elapsed().as_secs_f64()
            );
        }
    }
    let secs = start.elapsed().as_secs_f64();
    eprintln!(
        "mechanism fuzz: {cases} cases from seed {first:#x} in {secs:.1} s ({:.0}/s): {generated} checked and generated, {refused} refused with a position, {} failures",
        cases as f64 / secs,
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "rerun one with MECHGEN_FUZZ_SEED=<seed> MECHGEN_FUZZ_MECHANISMS=1\n\n{}",
        failures.join("\n\n")
    );
    // the generator must mostly make mechanisms the back end accepts
    assert!(
        generated * 2 > cases,
        "only {generated} of {cases} random mechanisms were generated"
    );
}

const WORKER: &str = "fuzz-worker";
static LAST_PANIC: Mutex<String> = Mutex::new(String::new());

fn last_panic() -> String {
    LAST_PANIC.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// The cases the fuzzer found, kept as files (`tests/fuzz_regressions/`):
/// each once panicked or hung.
#[test]
fn the_cases_the_fuzzer_found_stay_fixed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no regression cases in {}",
        dir.display()
    );
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let m = parse_mechanism(SOURCE, &text)
            .unwrap_or_else(|d| panic!("{}: refused by the front end:\n{d}", f.display()));
        let r = panic::catch_unwind(panic::AssertUnwindSafe(|| {
            back_end(&m, &text, &mut Rng::new(1))
        }));
        match r {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => panic!("{}: {e}", f.display()),
            Err(_) => panic!("{}: panicked", f.display()),
        }
    }
}
