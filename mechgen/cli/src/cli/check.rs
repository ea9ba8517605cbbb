//! `mechgen check FILE...`: mobility, assumptions, assembly at home and the
//! singularity margins there, as text or JSON.

use super::json::Json;
use super::number::{list, short};
use mechgen::model::{JointKind, Mechanism};
use std::fmt::Write;

/// Everything `check` reports for one valid file: the prepare stage's result.
pub struct Report(pub mechgen::Prepared);

impl std::ops::Deref for Report {
    type Target = mechgen::Prepared;
    fn deref(&self) -> &mechgen::Prepared {
        &self.0
    }
}

/// Analyse a checked mechanism; the error is a message for the user.
pub fn analyse(m: &Mechanism) -> Result<Report, String> {
    mechgen::prepare(m).map(Report).map_err(|d| d.located())
}

/// The singularity measures at a configuration, as `check` and `eval` print them.
pub fn margins_json(mg: &mechgen::analysis::Margins) -> Json {
    Json::obj(vec![
        (
            "jcp_sigma_min",
            mg.jcp_sigma_min.map_or(Json::Null, Json::Num),
        ),
        (
            "jbar_singular_values",
            Json::nums(mg.jbar_singular_values.iter().copied()),
        ),
        ("manipulability", Json::Num(mg.manipulability)),
        ("condition", Json::Num(mg.condition)),
        ("constraint_rank", Json::Num(mg.constraint_rank as f64)),
    ])
}

fn kind(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

/// "1 more component", "2 more components".
fn more_components(k: isize) -> String {
    format!("{k} more component{}", if k == 1 { "" } else { "s" })
}

impl Report {
    pub fn text(&self) -> String {
        let m = &self.mechanism;
        let mut s = String::new();
        let verdict = if self.home_warning.is_some() {
            "ok, with a warning"
        } else {
            "ok"
        };
        let _ = writeln!(
            s,
            "{}: {} ({}) {verdict}",
            m.source,
            m.name,
            m.space.as_str()
        );
        let joints: Vec<String> = m
            .joints
            .iter()
            .map(|j| {
                format!(
                    "{} ({}, {})",
                    j.name,
                    kind(j.kind),
                    if j.actuated { "active" } else { "passive" }
                )
            })
            .collect();
        let _ = writeln!(s, "  joints    {}", joints.join(", "));
        if !m.coupled.is_empty() {
            let _ = writeln!(s, "  coupled   {}", m.couplings().join(", "));
        }
        if m.closures.is_empty() {
            self.open_chain_text(&mut s);
        } else {
            self.closed_text(&mut s);
        }
        let a = &self.assembly;
        s.push_str(&mechgen::analysis::loops_text(m, &a.q));
        s
    }

    /// The counts, class, mobility, home and margins of a mechanism with
    /// closures.
    fn closed_text(&self, s: &mut String) {
        let m = &self.mechanism;
        let mo = &self.mobility;
        let _ = writeln!(
            s,
            "  counts    n = {}, n_a = {}, n_p = {}, r = {}, n_e = {}, n_t = {}",
            mo.n, mo.n_active, mo.n_passive, mo.r, mo.n_e, mo.n_t
        );
        let assumption = if mo.assumption3() {
            "Assumption 3 holds (n_a = n_e, n_p = r): eq. (7)-(8)".to_string()
        } else {
            format!(
                "Assumption 3 does not hold (n_a = {} != n_e = {}): the general case, J_cp+ and C",
                mo.n_active, mo.n_e
            )
        };
        let _ = writeln!(s, "  class     {}; {assumption}", mo.class());
        let redundancy = if mo.redundancy >= 0 {
            format!("redundancy left to the null space: {}", mo.redundancy)
        } else {
            format!(
                "the task has {} than the mechanism can move",
                more_components(-mo.redundancy)
            )
        };
        let _ = writeln!(
            s,
            "  mobility  Gruebler-Kutzbach {} ({} moving links); n - rank J_c at home = {}; {redundancy}",
            mo.gruebler, mo.links, self.instantaneous_mobility
        );
        for c in mechgen::analysis::closure_rows(m) {
            let _ = match &c.reason {
                None => writeln!(
                    s,
                    "  rows      {}: every row kept ({})",
                    c.chains,
                    c.kept.len()
                ),
                Some(why) => writeln!(
                    s,
                    "  rows      {}: kept {}; dropped {}: {why}",
                    c.chains,
                    c.kept.join(", "),
                    c.dropped.join(", ")
                ),
            };
        }
        let rows = &self.rows;
        if rows.generic_rank < rows.written {
            let _ = writeln!(
                s,
                "            generic rank of J_c {} of {} written rows, over {} closed configurations near home",
                rows.generic_rank, rows.written, rows.samples
            );
        }
        if let Some(w) = &rows.warning {
            let _ = writeln!(s, "            warning: {w}");
        }
        for l in &m.locked {
            let _ = writeln!(
                s,
                "  idle      {} locked at {:.9} (left out of theta): {}",
                l.name, l.value, l.reason
            );
        }
        let a = &self.assembly;
        let _ = writeln!(
            s,
            "  home      residual {} as written, {} assembled ({} iterations)",
            short(a.residual_before),
            short(a.residual_after),
            a.iterations
        );
        for (i, j) in m.joints.iter().enumerate() {
            if (a.q[i] - j.home).abs() > 1e-12 {
                let _ = writeln!(s, "            {} {} -> {:.9}", j.name, j.home, a.q[i]);
            }
        }
        if let Some(w) = &self.home_warning {
            let _ = writeln!(s, "            warning: {w}");
        }
        if !a.corrected_active.is_empty() {
            let largest = a
                .corrected_active
                .iter()
                .map(|&(_, from, to)| (to - from).abs())
                .fold(0.0, f64::max);
            let names: Vec<&str> = a
                .corrected_active
                .iter()
                .map(|&(i, _, _)| m.joints[i].name.as_str())
                .collect();
            let _ = writeln!(
                s,
                "            note: the passive joints alone cannot close this home; active joints {} moved by at most {} (the smallest change that closes the loops)",
                names.join(", "),
                short(largest)
            );
        }
        let mg = &self.home.margins;
        let jcp = match mg.jcp_sigma_min {
            Some(v) => short(v),
            None => "none (no passive joints)".into(),
        };
        let _ = writeln!(
            s,
            "  margins   rank J_c = {}, sigma_min(J_cp) = {jcp}, {}",
            mg.constraint_rank,
            self.task_margins()
        );
    }

    /// What holds for an open chain or a tree (no closures, so r = 0, every
    /// joint active, n_e = n and J_bar = J_m): the counts, the task's
    /// redundancy n - n_t, and the margins of the task Jacobian.
    fn open_chain_text(&self, s: &mut String) {
        let mo = &self.mobility;
        let _ = writeln!(
            s,
            "  counts    n = {}, n_t = {}; an open chain (no closures): r = 0, every joint active, n_e = n = {}",
            mo.n, mo.n_t, mo.n
        );
        let spare = mo.n as isize - mo.n_t as isize;
        let class = match spare {
            0 => "non-redundant (Definition 1): n = n_t".to_string(),
            d if d > 0 => format!("redundant (Definition 1): n - n_t = {d} left to the null space"),
            d => format!(
                "the task has {} than joints (n_t > n): not every task velocity is reachable",
                more_components(-d)
            ),
        };
        let _ = writeln!(
            s,
            "  class     {class}; J_bar = J_m (eq. 8 without passive joints)"
        );
        // a tree: the task frame's chain holds only some of the joints
        let m = &self.mechanism;
        let tip = &m.chains[m.end_effector];
        let mut moving = tip.joints();
        moving.sort_unstable();
        moving.dedup();
        if moving.len() < mo.n {
            let _ = writeln!(
                s,
                "  tree      the task frame (chain `{}`) is moved by {} of the {} joints; the other {} move other tips only (`eval` lists every chain's pose in chain_poses)",
                tip.name,
                moving.len(),
                mo.n,
                mo.n - moving.len()
            );
        }
        let _ = writeln!(s, "  home      as written (no loops to close)");
        let _ = writeln!(s, "  margins   {}", self.task_margins());
    }

    /// The singular values of the task rows of J_bar at home, the
    /// manipulability and the condition number (marked singular below
    /// [`SINGULAR_HOME`](mechgen::analysis::SINGULAR_HOME)).
    fn task_margins(&self) -> String {
        let mg = &self.home.margins;
        let sv = &mg.jbar_singular_values;
        let singular = match (sv.first(), sv.last()) {
            (Some(&max), Some(&min)) => min <= mechgen::analysis::SINGULAR_HOME * max,
            _ => false,
        };
        format!(
            "sigma(J_bar task) = {}, manipulability = {}, condition = {}{}",
            list(sv),
            short(mg.manipulability),
            short(mg.condition),
            if singular { " (singular)" } else { "" }
        )
    }

    /// The report as JSON, with the file's lint `warnings` (a JSON array).
    pub fn json(&self, warnings: Json) -> Json {
        let m = &self.mechanism;
        let mo = &self.mobility;
        let a = &self.assembly;
        let mg = &self.home.margins;
        Json::obj(vec![
            ("file", Json::str(&m.source)),
            ("name", Json::str(&m.name)),
            ("space", Json::str(m.space.as_str())),
            (
                "joints",
                Json::Arr(
                    m.joints
                        .iter()
                        .map(|j| {
                            Json::obj(vec![
                                ("name", Json::str(&j.name)),
                                ("type", Json::str(kind(j.kind))),
                                ("actuated", Json::Bool(j.actuated)),
                            ])
                        })
                        .collect(),
                ),
            ),
            (
                "coupled",
                Json::Arr(
                    m.coupled
                        .iter()
                        .map(|c| {
                            Json::obj(vec![
                                ("name", Json::str(&c.name)),
                                ("type", Json::str(kind(c.kind))),
                                ("master", Json::str(&m.joints[c.master].name)),
                                ("multiplier", Json::Num(c.multiplier.eval(&[]))),
                                ("offset", Json::Num(c.offset.eval(&[]))),
                            ])
                        })
                        .collect(),
                ),
            ),
            ("n", Json::Num(mo.n as f64)),
            ("n_a", Json::Num(mo.n_active as f64)),
            ("n_p", Json::Num(mo.n_passive as f64)),
            ("r", Json::Num(mo.r as f64)),
            ("n_e", Json::Num(mo.n_e as f64)),
            ("n_t", Json::Num(mo.n_t as f64)),
            ("class", Json::str(mo.class())),
            ("assumption3", Json::Bool(mo.assumption3())),
            ("redundancy", Json::Num(mo.redundancy as f64)),
            ("gruebler", Json::Num(mo.gruebler as f64)),
            (
                "instantaneous_mobility",
                Json::Num(self.instantaneous_mobility as f64),
            ),
            ("home_residual_before", Json::Num(a.residual_before)),
            ("home_residual", Json::Num(a.residual_after)),
            (
                "home",
                Json::Obj(
                    m.joints
                        .iter()
                        .zip(&a.q)
                        .map(|(j, &v)| (j.name.clone(), Json::Num(v)))
                        .collect(),
                ),
            ),
            (
                "home_warning",
                self.home_warning.as_ref().map_or(Json::Null, Json::str),
            ),
            (
                "closure_rows",
                Json::Arr(
                    mechgen::analysis::closure_rows(m)
                        .into_iter()
                        .map(|c| {
                            Json::obj(vec![
                                ("chains", Json::str(&c.chains)),
                                ("kept", Json::strs(&c.kept)),
                                ("dropped", Json::strs(&c.dropped)),
                                ("reason", c.reason.as_ref().map_or(Json::Null, Json::str)),
                            ])
                        })
                        .collect(),
                ),
            ),
            (
                "generic_constraint_rank",
                Json::Num(self.rows.generic_rank as f64),
            ),
            (
                "written_constraint_rows",
                Json::Num(self.rows.written as f64),
            ),
            (
                "rows_warning",
                self.rows.warning.as_ref().map_or(Json::Null, Json::str),
            ),
            (
                "locked",
                Json::Arr(
                    m.locked
                        .iter()
                        .map(|l| {
                            Json::obj(vec![
                                ("joint", Json::str(&l.name)),
                                ("value", Json::Num(l.value)),
                                ("reason", Json::str(&l.reason)),
                            ])
                        })
                        .collect(),
                ),
            ),
            ("margins", margins_json(mg)),
            ("warnings", warnings),
        ])
    }
}
