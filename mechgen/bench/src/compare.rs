//! `bench-compare OLD.jsonl NEW.jsonl`: two runs of `bench-summary` side by
//! side (or two sets of runs, each reduced by [`fastest_of`]). Per (mechanism, function, method) the ratio new/old of the medians,
//! and the same ratio divided by the geometric mean of all ratios ("drift
//! removed": a run on a busier machine is slower everywhere, which says
//! nothing about the code). A row is flagged when its drift-removed ratio
//! lies outside the noise band, measured by comparing two runs of the same
//! binary (BENCHMARKS.md, "Comparing two runs").

use std::collections::BTreeMap;

/// Default noise band, for the fastest of two runs per side: four runs of
/// one binary on the shared two-core machine, paired two against two, kept
/// every drift-removed ratio within ×1.31 (single runs: up to ×1.84;
/// BENCHMARKS.md, "Comparing two runs"); flag beyond ×1.35.
pub const NOISE_BAND: f64 = 1.35;

/// One line of `bench-summary`.
pub type Key = (String, String, String);

/// The rows of a `bench-summary` output: (mechanism, function, method) →
/// median ns; lines that are not such objects are skipped.
pub fn parse(text: &str) -> BTreeMap<Key, f64> {
    let mut rows = BTreeMap::new();
    for line in text.lines() {
        let (Some(m), Some(f), Some(me), Some(ns)) = (
            field(line, "mechanism"),
            field(line, "function"),
            field(line, "method"),
            field(line, "median_ns").and_then(|v| v.parse::<f64>().ok()),
        ) else {
            continue;
        };
        rows.insert((m.to_string(), f.to_string(), me.to_string()), ns);
    }
    rows
}

/// Several runs of `bench-summary` as one: per row the smallest median
/// (contention from other jobs only ever slows a measurement down, so the
/// minimum over runs is the steadiest estimate).
pub fn fastest_of(runs: &[BTreeMap<Key, f64>]) -> BTreeMap<Key, f64> {
    let mut out: BTreeMap<Key, f64> = BTreeMap::new();
    for run in runs {
        for (k, &ns) in run {
            out.entry(k.clone())
                .and_modify(|v| *v = v.min(ns))
                .or_insert(ns);
        }
    }
    out
}

/// The value of `"key":` in one flat JSON object line (strings unquoted;
/// `bench-summary` writes no escapes).
fn field<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!("\"{key}\":");
    let rest = &line[line.find(&pat)? + pat.len()..];
    if let Some(s) = rest.strip_prefix('"') {
        Some(&s[..s.find('"')?])
    } else {
        let end = rest.find([',', '}']).unwrap_or(rest.len());
        Some(rest[..end].trim())
    }
}

/// One compared row.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    pub key: Key,
    pub old_ns: f64,
    pub new_ns: f64,
    /// new / old.
    pub ratio: f64,
    /// `ratio` / the geometric mean of all ratios.
    pub normalized: f64,
}

/// The rows present in both runs (in key order), the geometric mean of
/// their ratios, and the keys found in only one of them.
pub struct Comparison {
    pub rows: Vec<Compared>,
    pub drift: f64,
    pub only_old: Vec<Key>,
    pub only_new: Vec<Key>,
}

pub fn compare(old: &BTreeMap<Key, f64>, new: &BTreeMap<Key, f64>) -> Comparison {
    let mut rows: Vec<Compared> = old
        .iter()
        .filter_map(|(k, &o)| {
            let &n = new.get(k)?;
            (o > 0.0 && n > 0.0).then(|| Compared {
                key: k.clone(),
                old_ns: o,
                new_ns: n,
                ratio: n / o,
                normalized: n / o,
            })
        })
        .collect();
    let drift = if rows.is_empty() {
        1.0
    } else {
        (rows.iter().map(|r| r.ratio.ln()).sum::<f64>() / rows.len() as f64).exp()
    };
    for r in &mut rows {
        r.normalized = r.ratio / drift;
    }
    let missing = |a: &BTreeMap<Key, f64>, b: &BTreeMap<Key, f64>| {
        a.keys().filter(|k| !b.contains_key(*k)).cloned().collect()
    };
    Comparison {
        rows,
        drift,
        only_old: missing(old, new),
        only_new: missing(new, old),
    }
}

/// The `p`-quantile (0..=1, nearest rank) of |ln normalized| over the rows,
/// as a factor: the noise band two runs of one binary show.
pub fn spread(rows: &[Compared], p: f64) -> f64 {
    let mut logs: Vec<f64> = rows.iter().map(|r| r.normalized.ln().abs()).collect();
    if logs.is_empty() {
        return 1.0;
    }
    logs.sort_by(f64::total_cmp);
    let i = ((p * logs.len() as f64).ceil() as usize).clamp(1, logs.len()) - 1;
    logs[i].exp()
}

/// Whether a row lies outside the band (slower or faster by more than it).
pub fn flagged(r: &Compared, band: f64) -> bool {
    r.normalized > band || r.normalized < 1.0 / band
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(m: &str, f: &str, me: &str, ns: f64) -> String {
        format!("{{\"mechanism\":\"{m}\",\"function\":\"{f}\",\"method\":\"{me}\",\"median_ns\":{ns:.1},\"ratio\":1.00}}")
    }

    #[test]
    fn parses_the_lines_of_bench_summary() {
        let text = format!(
            "{}\nnot json\n{}\n",
            line("four_bar", "chain_poses", "generated", 40.9),
            line("panda", "task_pose+reduced_jacobian", "k", 1234.5)
        );
        let rows = parse(&text);
        assert_eq!(rows.len(), 2);
        let k = (
            "panda".into(),
            "task_pose+reduced_jacobian".into(),
            "k".into(),
        );
        assert_eq!(rows[&k], 1234.5);
    }

    #[test]
    fn several_runs_keep_the_fastest_median() {
        let a = parse(&line("m", "f", "generated", 120.0));
        let b = parse(&format!(
            "{}\n{}",
            line("m", "f", "generated", 100.0),
            line("m", "g", "k", 7.0)
        ));
        let both = fastest_of(&[a, b]);
        assert_eq!(both.len(), 2);
        assert_eq!(both[&("m".into(), "f".into(), "generated".into())], 100.0);
    }

    #[test]
    fn drift_is_removed_and_outliers_are_flagged() {
        // Everything 2x slower (a busier machine), one row 2x slower still.
        let old: String = (0..10)
            .map(|i| line("m", &format!("f{i}"), "generated", 100.0) + "\n")
            .collect();
        let mut new: String = (0..9)
            .map(|i| line("m", &format!("f{i}"), "generated", 200.0) + "\n")
            .collect();
        new.push_str(&line("m", "f9", "generated", 400.0));
        new.push_str(&format!("\n{}", line("m", "g", "generated", 1.0)));
        let c = compare(&parse(&old), &parse(&new));
        assert_eq!(c.rows.len(), 10);
        let expected_drift = (9.0 * 2f64.ln() + 4f64.ln()) / 10.0;
        assert!((c.drift.ln() - expected_drift).abs() < 1e-12);
        let flags: Vec<&str> = c
            .rows
            .iter()
            .filter(|r| flagged(r, NOISE_BAND))
            .map(|r| r.key.1.as_str())
            .collect();
        assert_eq!(flags, ["f9"]);
        assert_eq!(c.only_new.len(), 1);
        assert!(c.only_old.is_empty());
        // the others are 2 / 2^1.1 = 2^-0.1 off, f9 is 4 / 2^1.1 = 2^0.9
        assert!((spread(&c.rows, 1.0) - 2f64.powf(0.9)).abs() < 1e-12);
    }
}
