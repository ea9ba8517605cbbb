//! The CSV of a run: one row per step.

use super::run::Run;
use std::fmt::Write;

/// Column names of [`to_csv`].
pub fn header(run: &Run) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for c in &run.task_names {
        h.push(format!("{c}_d"));
        h.push(c.clone());
        h.push(format!("e_{c}"));
    }
    for j in &run.joint_names {
        h.push(format!("q_{j}"));
    }
    for j in &run.active_names {
        h.push(format!("u_{j}"));
    }
    for s in [
        "residual",
        "sigma_min",
        "lambda",
        "damping",
        "saturated",
        "manipulability",
        "jcp_sigma_min",
    ] {
        h.push(s.to_string());
    }
    h
}

/// The run as CSV text (header line, then one row per step; full precision).
pub fn to_csv(run: &Run) -> String {
    let mut out = header(run).join(",");
    out.push('\n');
    for s in &run.samples {
        let mut row: Vec<String> = vec![format!("{}", s.t)];
        for ((d, a), e) in s.desired.iter().zip(&s.actual).zip(&s.error) {
            row.push(format!("{d:e}"));
            row.push(format!("{a:e}"));
            row.push(format!("{e:e}"));
        }
        row.extend(s.q.iter().map(|v| format!("{v:e}")));
        row.extend(s.u.iter().map(|v| format!("{v:e}")));
        row.push(format!("{:e}", s.residual));
        row.push(format!("{:e}", s.sigma_min));
        row.push(format!("{:e}", s.lambda));
        row.push(u8::from(s.damping).to_string());
        row.push(u8::from(s.saturated).to_string());
        row.push(format!("{:e}", s.manipulability));
        row.push(format!("{:e}", s.jcp_sigma_min));
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}
