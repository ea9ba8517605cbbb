//! The lists the index writes (`MECHANISMS`, `MOBILE_ROBOTS`,
//! `for_each_mechanism!`, `for_each_mobile_robot!`) are the files of the
//! folders (`mechanisms/`, `mjcf/`, `gepetto/`, `onshape/`; `mobile/`): a YAML
//! file added to one is in them after the next build.

use mechgen_test_support::{yaml_stems, MECHANISM_FOLDERS};

/// Collects the names `for_each_…!` passes into the vector named after them.
macro_rules! push_name {
    ($m:ident, $into:ident) => {
        $into.push(stringify!($m));
    };
}

#[test]
fn mechanisms_are_the_yaml_files_of_the_folder() {
    // the files of the folders build.rs names, sorted by module name
    let mut files: Vec<String> = MECHANISM_FOLDERS
        .iter()
        .flat_map(|f| yaml_stems(f))
        .collect();
    files.sort();
    assert_eq!(mechanisms::MECHANISMS, files.as_slice());
}

#[test]
fn mobile_robots_are_the_yaml_files_of_mobile() {
    assert_eq!(mechanisms::MOBILE_ROBOTS, yaml_stems("mobile").as_slice());
}

#[test]
#[allow(clippy::vec_init_then_push)] // the pushes are the macro's expansion
fn for_each_mechanism_calls_the_macro_once_per_module() {
    let mut names: Vec<&str> = Vec::new();
    mechanisms::for_each_mechanism!(push_name, names);
    assert_eq!(names, mechanisms::MECHANISMS);
    let mut robots: Vec<&str> = Vec::new();
    mechanisms::for_each_mobile_robot!(push_name, robots);
    assert_eq!(robots, mechanisms::MOBILE_ROBOTS);
}

/// The name passed is the module itself: its constants are reachable.
#[test]
#[allow(clippy::vec_init_then_push)] // the pushes are the macro's expansion
fn the_names_are_the_modules() {
    macro_rules! joints {
        ($m:ident, $into:ident) => {
            $into.push(mechanisms::$m::N);
        };
    }
    let mut n: Vec<usize> = Vec::new();
    mechanisms::for_each_mechanism!(joints, n);
    assert_eq!(n.len(), mechanisms::MECHANISMS.len());
    assert!(n.iter().all(|&k| k > 0), "{n:?}");
}
