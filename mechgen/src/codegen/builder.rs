//! The `build.rs` facade, in the style of prost-build: name the mechanism
//! files, and the builder writes one module per file to `OUT_DIR` (only when
//! its bytes changed), tells cargo to rerun when a file changes, and returns
//! every front-end error as one readable error.
//!
//! ```no_run
//! // build.rs, in `fn main()`:
//! if let Err(e) = mechgen::Builder::new().mechanism("four_bar.yaml").compile() {
//!     eprintln!("{e}");
//!     std::process::exit(1);
//! }
//! ```
//! and in the crate: `mechgen_runtime::include_mechanism!("four_bar");`.
//! With [`Builder::index`] the builder also writes one file that includes
//! every module and lists them: `MECHANISMS`, `MOBILE_ROBOTS` and the macros
//! `for_each_mechanism!(m)` (→ `m!(four_bar); m!(panda); …`) and
//! `for_each_mobile_robot!(m)`, for tests and benches that cover every file.
//!
//! A URDF robot (or an MJCF model) is generated without a committed YAML
//! file by [`Builder::urdf`] ([`Builder::mjcf`]; the module is named after the
//! robot), or, with closures and overrides, by a small mechanism file that
//! imports it (`imports: [{ urdf: robot.urdf, tips: [...] }]`, see
//! [`crate::frontend::imports`]).

use super::{generate_with, GenerateError, Settings, Trig};
use crate::analysis::lints;
use crate::frontend::{self, diagnostic::Diagnostics, wheels::Parsed};
use crate::import::{import_mjcf, import_urdf, MjcfOptions, UrdfOptions};
use crate::model::Mechanism;
use std::fmt;
use std::path::{Path, PathBuf};

/// The `build.rs` facade, in the style of prost-build: mechanism files (and URDF robots) in, one generated module each in `OUT_DIR` (written only when changed, with `cargo:rerun-if-changed`), and an optional index.
#[derive(Default, Debug, Clone)]
pub struct Builder {
    files: Vec<PathBuf>,
    imports: Vec<(PathBuf, Import)>,
    out_dir: Option<PathBuf>,
    index: Option<String>,
    cargo: bool,
    settings: Settings,
    deny_warnings: bool,
}

/// A robot description imported as a mechanism.
#[derive(Debug, Clone)]
enum Import {
    Urdf(UrdfOptions),
    Mjcf(MjcfOptions),
}

impl Import {
    fn yaml(&self, file: &str, text: &str) -> Result<String, Diagnostics> {
        match self {
            Import::Urdf(o) => import_urdf(file, text, o),
            Import::Mjcf(o) => import_mjcf(file, text, o),
        }
    }
}

/// Everything that went wrong, for all files at once.
#[derive(Debug)]
pub enum BuildError {
    /// Problems in the files: each with its `file:line:column`.
    Invalid(Diagnostics),
    /// A valid file whose mechanism cannot be generated.
    Generate {
        /// The file.
        file: String,
        /// Why it cannot be generated.
        error: GenerateError,
    },
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        error: std::io::Error,
    },
    /// `OUT_DIR` is not set and no output folder was given.
    NoOutDir,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Invalid(d) => write!(f, "{d}"),
            BuildError::Generate { file, error } => write!(f, "error: {file}: {error}"),
            BuildError::Io { path, error } => write!(f, "error: {}: {error}", path.display()),
            BuildError::NoOutDir => write!(
                f,
                "error: OUT_DIR is not set: call the builder from build.rs, or give it .out_dir(...)"
            ),
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BuildError::Invalid(d) => Some(d),
            BuildError::Generate { error, .. } => Some(error),
            BuildError::Io { error, .. } => Some(error),
            BuildError::NoOutDir => None,
        }
    }
}

impl Builder {
    /// A builder with no files and the default [`Settings`].
    pub fn new() -> Self {
        Builder {
            cargo: true,
            ..Default::default()
        }
    }

    /// How the generated code computes sines and cosines (default [`Trig::Batched`]).
    pub fn trig(mut self, trig: Trig) -> Self {
        self.settings = self.settings.trig(trig);
        self
    }

    /// Add one mechanism file.
    pub fn mechanism(mut self, path: impl AsRef<Path>) -> Self {
        self.files.push(path.as_ref().to_path_buf());
        self
    }

    /// Add a URDF robot, imported as by `mechgen import urdf` (one chain per tip).
    pub fn urdf(mut self, path: impl AsRef<Path>, options: UrdfOptions) -> Self {
        self.imports
            .push((path.as_ref().to_path_buf(), Import::Urdf(options)));
        self
    }

    /// Add an MJCF model, imported as by `mechgen import mjcf` (one chain per
    /// tip, its `<equality>` loops as closures; docs/mjcf.md).
    pub fn mjcf(mut self, path: impl AsRef<Path>, options: MjcfOptions) -> Self {
        self.imports
            .push((path.as_ref().to_path_buf(), Import::Mjcf(options)));
        self
    }

    /// Add every `*.yaml` file of a folder, in name order.
    pub fn mechanisms_in(mut self, dir: impl AsRef<Path>) -> Result<Self, BuildError> {
        let dir = dir.as_ref();
        let entries = std::fs::read_dir(dir).map_err(|error| BuildError::Io {
            path: dir.to_path_buf(),
            error,
        })?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
            .collect();
        found.sort();
        if self.cargo {
            println!("cargo:rerun-if-changed={}", dir.display());
        }
        self.files.extend(found);
        Ok(self)
    }

    /// Write to this folder instead of `OUT_DIR`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Also write a file of this name that includes every generated module,
    /// for `include!(concat!(env!("OUT_DIR"), "/<name>"))`, with
    /// `pub const MECHANISMS: &[&str]` and `pub const MOBILE_ROBOTS: &[&str]`
    /// (the module names, sorted) and two exported macros that call a macro
    /// once per module: `for_each_mechanism!(m)` expands to `m!(four_bar);
    /// m!(panda); …`, `for_each_mechanism!(m, ARGS)` to `m!(four_bar, ARGS);
    /// …`, and `for_each_mobile_robot!` likewise (`docs/builder.md`). Include
    /// one index per crate (the macros are `#[macro_export]`ed at its root).
    pub fn index(mut self, file_name: &str) -> Self {
        self.index = Some(file_name.to_string());
        self
    }

    /// The generator [`Settings`] for every module (runtime path,
    /// visibility, functions).
    pub fn settings(mut self, settings: Settings) -> Self {
        self.settings = settings;
        self
    }

    /// Do not print `cargo:` lines (outside build scripts). Without them the
    /// modules are not declared to the compiler, so `include_mechanism!`
    /// refuses them: include the written files with `include!` instead.
    pub fn quiet(mut self) -> Self {
        self.cargo = false;
        self
    }

    /// Make the warnings of `mechgen check` (angles in degrees, mixed units,
    /// ...: [`lints`](crate::analysis::lints)) errors; without it they are
    /// printed as `cargo:warning=` lines.
    pub fn deny_warnings(mut self) -> Self {
        self.deny_warnings = true;
        self
    }

    /// Read, check and generate every file; write the modules.
    pub fn compile(self) -> Result<Vec<PathBuf>, BuildError> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir)?,
        };
        let mut problems = Diagnostics::default();
        // holonomic mechanisms (Ok) and mobile robots (Err), in file order
        let mut mechanisms = Vec::new();
        let sources = self
            .files
            .iter()
            .map(|p| (p, None))
            .chain(self.imports.iter().map(|(p, o)| (p, Some(o))));
        for (path, imported) in sources {
            if self.cargo {
                println!("cargo:rerun-if-changed={}", path.display());
                if let Some(Import::Urdf(UrdfOptions {
                    loops: Some(loops), ..
                })) = imported
                {
                    println!("cargo:rerun-if-changed={}", loops.display());
                }
            }
            let shown = display_name(path);
            let text = match std::fs::read_to_string(path) {
                Ok(t) => t,
                Err(error) => {
                    return Err(BuildError::Io {
                        path: path.clone(),
                        error,
                    })
                }
            };
            let dir = path.parent().unwrap_or(Path::new(""));
            if self.cargo && imported.is_none() {
                for dependency in frontend::imports::dependencies(&text, dir) {
                    println!("cargo:rerun-if-changed={}", dependency.display());
                }
            }
            let parsed = match imported {
                None => frontend::wheels::parse_file_in(&shown, &text, dir),
                Some(import) => import.yaml(&shown, &text).and_then(|yaml| {
                    frontend::parse_mechanism_in(&format!("{shown} (imported)"), &yaml, dir)
                        .map(|m| Parsed::Mechanism(Box::new(m)))
                }),
            };
            match parsed {
                Ok(Parsed::Mechanism(m)) => {
                    if imported.is_none() {
                        self.warnings(&shown, &text, &m, &mut problems);
                    }
                    mechanisms.push(Ok(*m))
                }
                Ok(Parsed::Mobile(r)) => mechanisms.push(Err(r)),
                Err(d) => problems.extend(d),
            }
        }
        if !problems.items.is_empty() {
            return Err(BuildError::Invalid(problems));
        }
        std::fs::create_dir_all(&out).map_err(|error| BuildError::Io {
            path: out.clone(),
            error,
        })?;
        let mut written = Vec::new();
        let mut names = Vec::new();
        let mut mobile = Vec::new();
        for m in &mechanisms {
            let (generated, source) = match m {
                Ok(m) => (generate_with(m, &self.settings), &m.source),
                Err(r) => (super::nonholonomic::generate_mobile(r), &r.source),
            };
            let generated = generated.map_err(|error| BuildError::Generate {
                file: source.clone(),
                error,
            })?;
            let path = out.join(format!("{}.rs", generated.name));
            write_if_changed(&path, &generated.source)?;
            written.push(path);
            mobile.push(m.is_err());
            names.push(generated.name);
        }
        if let Some(name) = &self.index {
            write_if_changed(&out.join(name), &index_source(&names, &mobile))?;
        }
        if self.cargo {
            for line in super::declare::cargo_lines(&names) {
                println!("{line}");
            }
        }
        Ok(written)
    }
}

impl Builder {
    /// The lints of one file: problems when denied, else `cargo:warning=`.
    fn warnings(&self, file: &str, text: &str, m: &Mechanism, problems: &mut Diagnostics) {
        if !self.deny_warnings && !self.cargo {
            return;
        }
        let items = lints::warnings(file, text, m);
        if self.deny_warnings {
            problems.extend(Diagnostics::from_items(file, text, items));
        } else if self.cargo {
            for d in items {
                let (l, c) = (d.span.line, d.span.col);
                println!("cargo:warning={file}:{l}:{c}: {}", d.message);
            }
        }
    }
}

/// The index: an `include!` of every module, the lists `MECHANISMS` and
/// `MOBILE_ROBOTS` of their names (sorted) and the macros
/// `for_each_mechanism!` / `for_each_mobile_robot!`, which call a macro once
/// per module with its name (and whatever follows the macro's name).
fn index_source(names: &[String], mobile: &[bool]) -> String {
    let mut out = String::new();
    for name in names {
        out.push_str(&format!(
            "include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\"));\n"
        ));
    }
    for (robots, list, each, what) in [
        (
            false,
            "MECHANISMS",
            "for_each_mechanism",
            "holonomic mechanism",
        ),
        (
            true,
            "MOBILE_ROBOTS",
            "for_each_mobile_robot",
            "mobile robot",
        ),
    ] {
        let mut of_kind: Vec<&str> = names
            .iter()
            .zip(mobile)
            .filter(|(_, &m)| m == robots)
            .map(|(n, _)| n.as_str())
            .collect();
        of_kind.sort_unstable();
        let quoted: Vec<String> = of_kind.iter().map(|n| format!("{n:?}")).collect();
        out.push_str(&format!(
            "\n/// The module name of every {what} of this index, sorted.\n\
             pub const {list}: &[&str] = &[{}];\n",
            quoted.join(", ")
        ));
        let calls: String = of_kind
            .iter()
            .map(|n| format!("        $($callback)::+!({n} $(, $($args)*)?);\n"))
            .collect();
        out.push_str(&format!(
            "\n/// `{each}!(m)` calls `m!(NAME)` once per {what} of this index\n\
             /// (sorted; `NAME` is the module's name); `{each}!(m, ARGS)` calls\n\
             /// `m!(NAME, ARGS)`.\n\
             #[macro_export]\n\
             macro_rules! {each} {{\n    \
             ($($callback:ident)::+ $(, $($args:tt)*)?) => {{\n{calls}    }};\n}}\n"
        ));
    }
    out
}

/// The path as a reader should see it in messages and headers: relative to
/// the crate being built when it lies inside it, never absolute otherwise
/// (absolute paths would make the output depend on the machine).
fn display_name(path: &Path) -> String {
    let base = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    let rel = base
        .as_deref()
        .and_then(|b| path.strip_prefix(b).ok())
        .unwrap_or(path);
    if rel.is_absolute() {
        rel.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        rel.to_string_lossy().replace('\\', "/")
    }
}

/// Write only when the bytes differ, so that cargo does not rebuild for nothing.
pub fn write_if_changed(path: &Path, contents: &str) -> Result<(), BuildError> {
    if std::fs::read(path).is_ok_and(|old| old == contents.as_bytes()) {
        return Ok(());
    }
    std::fs::write(path, contents).map_err(|error| BuildError::Io {
        path: path.to_path_buf(),
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::index_source;

    #[test]
    fn the_index_lists_each_kind_sorted_whatever_the_file_order() {
        let names = ["slider", "unicycle", "arm", "car"].map(String::from);
        let index = index_source(&names, &[false, true, false, true]);
        assert!(index.contains("\"/slider.rs\"") && index.contains("\"/car.rs\""));
        assert!(index.contains("pub const MECHANISMS: &[&str] = &[\"arm\", \"slider\"];"));
        assert!(index.contains("pub const MOBILE_ROBOTS: &[&str] = &[\"car\", \"unicycle\"];"));
        let calls = |from: &str| -> Vec<String> {
            let body = &index[index.find(&format!("macro_rules! {from}")).unwrap()..];
            let body = &body[..body.find("};").unwrap()];
            body.lines()
                .filter_map(|l| l.trim().strip_prefix("$($callback)::+!("))
                .map(|l| l.split_whitespace().next().unwrap().to_string())
                .collect()
        };
        assert_eq!(calls("for_each_mechanism"), ["arm", "slider"]);
        assert_eq!(calls("for_each_mobile_robot"), ["car", "unicycle"]);
    }
}
