//! The modules a build script's [`Builder`](super::Builder) wrote, declared to
//! the compiler so that `mechgen_runtime::include_mechanism!("NAME")` includes
//! a module only when it was written, and otherwise fails to compile with the
//! list of the modules that were (not with a missing file in `OUT_DIR`).

use std::sync::Mutex;

/// Every module written by this build script so far (a build script may run
/// several builders; cargo keeps the last `rustc-env` of a name).
static WRITTEN: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// The `cargo:` lines that declare `names` (and the modules declared before
/// in this process): one `cfg(mechgen_module = "NAME")` each, and their sorted
/// list in the compile-time variable `MECHGEN_MODULES`.
pub fn cargo_lines(names: &[String]) -> Vec<String> {
    let mut all = WRITTEN
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    all.extend(names.iter().cloned());
    all.sort();
    all.dedup();
    lines(names, &all)
}

fn lines(names: &[String], all: &[String]) -> Vec<String> {
    let mut out = vec!["cargo:rustc-check-cfg=cfg(mechgen_module, values(any()))".to_string()];
    out.extend(
        names
            .iter()
            .map(|n| format!("cargo:rustc-cfg=mechgen_module=\"{n}\"")),
    );
    out.push(format!(
        "cargo:rustc-env=MECHGEN_MODULES={}",
        all.join(", ")
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declares_each_module_and_the_list_so_far() {
        let first = cargo_lines(&["zz_b".to_string()]);
        assert!(first.contains(&"cargo:rustc-cfg=mechgen_module=\"zz_b\"".to_string()));
        let second = cargo_lines(&["zz_a".to_string()]);
        assert!(!second.iter().any(|l| l.contains("mechgen_module=\"zz_b\"")));
        let env = second.last().unwrap();
        assert!(env.starts_with("cargo:rustc-env=MECHGEN_MODULES="));
        let a = env.find("zz_a").unwrap();
        let b = env
            .find("zz_b")
            .expect("the first builder's module is still listed");
        assert!(a < b, "sorted: {env}");
    }
}
