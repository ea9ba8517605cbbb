//! `mechgen eval FILE [--set NAME=VALUE]... [--json]`: the kinematics at one
//! configuration, in the JSON contract of eval-json.md.

use super::json::Json;
use mechgen::analysis;
use mechgen::analysis::Dense;
use mechgen::model::{Mechanism, Space};

/// The evaluation and whether it is a success (`solved`).
pub struct Evaluation {
    pub json: Json,
    pub solved: bool,
}

/// A labelled matrix of the contract: `{"rows", "cols", "data"}`.
pub fn matrix(rows: Vec<String>, cols: Vec<String>, m: &Dense) -> Json {
    Json::obj(vec![
        ("rows", Json::strs(rows)),
        ("cols", Json::strs(cols)),
        (
            "data",
            Json::Arr(
                (0..m.nrows())
                    .map(|i| Json::nums((0..m.ncols()).map(|j| m[(i, j)])))
                    .collect(),
            ),
        ),
    ])
}

/// A frame of the contract: planar `{x, y, phi}`, spatial `{position,
/// rotation}` (rows of R), from a flat pose (planar x, y, φ; spatial the
/// position then R row by row).
fn pose_json(space: Space, pose: &[f64]) -> Json {
    match space {
        Space::Planar => Json::obj(vec![
            ("x", Json::Num(pose[0])),
            ("y", Json::Num(pose[1])),
            ("phi", Json::Num(pose[2])),
        ]),
        Space::Spatial => Json::obj(vec![
            ("position", Json::nums(pose[..3].iter().copied())),
            (
                "rotation",
                Json::Arr(
                    pose[3..12]
                        .chunks(3)
                        .map(|r| Json::nums(r.iter().copied()))
                        .collect(),
                ),
            ),
        ]),
    }
}

/// Parse `NAME=VALUE` settings against the joint names; the values are
/// expressions of the format ([`read_setting`](super::set_value::read_setting)),
/// and a value outside the joint's limits is warned about on standard error.
pub fn parse_sets(m: &Mechanism, sets: &[String]) -> Result<Vec<(usize, f64)>, String> {
    sets.iter()
        .map(|s| {
            let set = super::set_value::read_setting(m, s)?;
            if let Some(w) = &set.warning {
                eprintln!("warning: {w}");
            }
            Ok((set.joint, set.value))
        })
        .collect()
}

pub fn evaluate(m: &Mechanism, sets: &[(usize, f64)]) -> Result<Evaluation, String> {
    evaluate_from(m, sets, &[])
}

/// [`evaluate`] starting from home with the `from` values (`--from`): the
/// loops are closed there (on the mode of that warm start), and active
/// `sets` are then reached by continuation (see `analysis::continuation`).
pub fn evaluate_from(
    m: &Mechanism,
    sets: &[(usize, f64)],
    from: &[(usize, f64)],
) -> Result<Evaluation, String> {
    let prepared = mechgen::prepare(m).map_err(|d| d.located())?;
    // Joints locked to remove an idle motion leave θ (docs/method.md).
    let (sets, from) = (
        super::set_value::renumbered(m, &prepared.mechanism, sets)?,
        super::set_value::renumbered(m, &prepared.mechanism, from)?,
    );
    let (sets, from, m) = (&sets[..], &from[..], &prepared.mechanism);
    let ev = &prepared.evaluator;
    let home = prepared.assembly.q.clone();
    let set_passive = sets.iter().filter(|(i, _)| !m.joints[*i].actuated).count();
    let all_passive_set = ev.passive.iter().all(|p| sets.iter().any(|(i, _)| i == p));
    if set_passive > 0 && !(all_passive_set && sets.len() >= m.joints.len()) {
        return Err(
            "--set either active joints only (the passive ones are solved), or every joint (evaluated as given)"
                .into(),
        );
    }
    let (mut q, mut error) = match super::eval_path::start(ev, m, home, from) {
        Ok(q) => (q, None),
        Err((q, e)) => (q, Some(e)),
    };
    if set_passive > 0 {
        for &(i, v) in sets {
            q[i] = v;
        }
    } else if !sets.is_empty() && error.is_none() {
        match super::eval_path::reach(ev, m, &q, sets, !from.is_empty()) {
            Ok(reached) => q = reached,
            Err((reached, e)) => {
                q = reached;
                error = Some(e);
            }
        }
    }
    let c = analysis::configuration(ev, m, &q);
    let residual = c.numbers.residual.norm();
    let names: Vec<String> = m.joints.iter().map(|j| j.name.clone()).collect();
    let pick = |idx: &[usize]| -> Vec<String> { idx.iter().map(|&i| names[i].clone()).collect() };
    let tw: Vec<String> = m
        .space
        .twist_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let pose = pose_json(m.space, &c.numbers.poses[m.end_effector]);
    let chain_poses = Json::Obj(
        m.chains
            .iter()
            .zip(&c.numbers.poses)
            .map(|(ch, p)| (ch.name.clone(), pose_json(m.space, p)))
            .collect(),
    );
    let stacked_rows: Vec<String> = m
        .chains
        .iter()
        .flat_map(|ch| tw.iter().map(move |t| format!("{}.{t}", ch.name)))
        .collect();
    let constraint_rows = ev.kinematics.constraint_rows.clone();
    let mut pairs: Vec<(&str, Json)> = vec![
        ("name", Json::str(&m.name)),
        ("space", Json::str(m.space.as_str())),
        (
            "joints",
            Json::Obj(
                names
                    .iter()
                    .cloned()
                    .zip(q.iter().map(|&v| Json::Num(v)))
                    .collect(),
            ),
        ),
        ("active", Json::strs(pick(&ev.active))),
        ("passive", Json::strs(pick(&ev.passive))),
    ];
    if !m.coupled.is_empty() {
        let values = ev.coupled(&q);
        pairs.push((
            "coupled",
            Json::Obj(
                m.coupled
                    .iter()
                    .map(|c| c.name.clone())
                    .zip(values.into_iter().map(Json::Num))
                    .collect(),
            ),
        ));
    }
    pairs.push(("solved", Json::Bool(error.is_none())));
    pairs.push(("residual", Json::Num(residual)));
    if let Some(e) = &error {
        pairs.push(("error", Json::str(e)));
    }
    pairs.push(("pose", pose));
    pairs.push(("chain_poses", chain_poses));
    pairs.push((
        "stacked_jacobian",
        matrix(stacked_rows, names.clone(), &c.numbers.stacked_jacobian),
    ));
    pairs.push((
        "constraint_jacobian",
        matrix(
            constraint_rows.clone(),
            names.clone(),
            &c.numbers.constraint_jacobian,
        ),
    ));
    pairs.push((
        "manipulator_jacobian",
        matrix(tw.clone(), names.clone(), &c.numbers.manipulator_jacobian),
    ));
    match &c.reduced {
        Ok(r) => {
            pairs.push((
                "reduced_jacobian",
                matrix(tw.clone(), pick(&ev.active), &r.jbar),
            ));
            pairs.push((
                "consistency",
                matrix(constraint_rows, pick(&ev.active), &r.consistency),
            ));
        }
        Err(e) => {
            pairs.push(("reduced_jacobian", Json::Null));
            pairs.push(("reduced_jacobian_error", Json::str(e.to_string())));
            pairs.push(("consistency", Json::Null));
        }
    }
    pairs.push(("singularity", super::check::margins_json(&c.margins)));
    Ok(Evaluation {
        json: Json::obj(pairs),
        solved: error.is_none(),
    })
}
