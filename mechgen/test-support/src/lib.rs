//! Dev-only helpers shared by the tests and benches of the workspace (no
//! dependencies): [`Rng`], the one seeded generator of the tests, and the
//! files of `mechanisms/` ([`yaml_path`], [`yaml_source`], [`yaml_stems`]).

use std::path::PathBuf;

mod rng;
pub use rng::Rng;

/// The folder `mechanisms/` of the repository.
pub fn mechanisms_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../mechanisms")
}

/// The folders of `mechanisms/` whose files the `mechanisms` crate compiles
/// as mechanisms, in the order of its build.rs (`mobile/` apart).
pub const MECHANISM_FOLDERS: [&str; 4] = ["", "mjcf", "gepetto", "onshape"];

/// The file `mechanisms/NAME.yaml` (`NAME` may name a subfolder:
/// `mobile/unicycle`), or a module's file in one of [`MECHANISM_FOLDERS`]
/// (`cassie_leg` is `mjcf/cassie_leg.yaml`).
pub fn yaml_path(name: &str) -> PathBuf {
    let dir = mechanisms_dir();
    MECHANISM_FOLDERS
        .iter()
        .map(|f| dir.join(f).join(format!("{name}.yaml")))
        .find(|p| p.exists())
        .unwrap_or_else(|| dir.join(format!("{name}.yaml")))
}

/// The text of `mechanisms/NAME.yaml`.
pub fn yaml_source(name: &str) -> String {
    let path = yaml_path(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The names (file stems) of the `*.yaml` files of `mechanisms/SUBFOLDER`
/// (`""` for `mechanisms/` itself), sorted: what a directory listing says,
/// to compare the generated lists with.
pub fn yaml_stems(subfolder: &str) -> Vec<String> {
    let dir = mechanisms_dir().join(subfolder);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let p = e.ok()?.path();
            let ext = p.extension()?;
            if ext != "yaml" && ext != "yml" {
                return None;
            }
            Some(p.file_stem()?.to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of xorshift64* from seed 1, computed by hand from
    /// the three shifts and the multiplier.
    #[test]
    fn rng_is_xorshift64_star() {
        let mut x: u64 = 1;
        let mut expected = Vec::new();
        for _ in 0..3 {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            expected.push(x.wrapping_mul(0x2545_F491_4F6C_DD1D));
        }
        let mut r = Rng::new(0);
        let got: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(got, expected);
        assert_eq!(expected[0], 5_180_492_295_206_395_165);
    }

    #[test]
    fn ranges_stay_in_bounds() {
        let mut r = Rng::new(7);
        for _ in 0..1000 {
            let x = r.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x), "{x}");
            assert!(r.below(5) < 5);
        }
        assert_eq!(r.below(0), 0);
    }

    #[test]
    fn the_yaml_files_are_found() {
        let stems = yaml_stems("");
        assert!(stems.iter().any(|s| s == "four_bar"), "{stems:?}");
        assert!(yaml_source("four_bar").contains("four_bar"));
        assert!(yaml_stems("mobile").iter().any(|s| s == "unicycle"));
    }
}
