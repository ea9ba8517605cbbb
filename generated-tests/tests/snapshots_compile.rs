//! The committed snapshots of `snapshots/`, compiled (and linted by clippy)
//! as this test target: each file is one generated module as `mechgen
//! generate` writes it, checked against the generator by
//! `tests/generated_source.rs` (a separate target, so that a snapshot that
//! no longer compiles can still be regenerated).

/// `pub mod NAME { include!("../snapshots/FOLDER/NAME.rs"); }` for each,
/// and `FILES`, their names.
macro_rules! snapshots {
    ($folder:literal: $($name:ident),* $(,)?) => {
        /// The snapshot files of this folder, compiled below.
        pub const FILES: &[&str] = &[$(stringify!($name)),*];
        $(
            #[doc = concat!("`snapshots/", $folder, "/", stringify!($name), ".rs`.")]
            // Named after its file, which holds the module of that name.
            #[allow(clippy::module_inception)]
            pub mod $name {
                include!(concat!("../snapshots/", $folder, "/", stringify!($name), ".rs"));
            }
        )*
    };
}

/// The modules of `mechanisms/`.
pub mod mechanisms {
    snapshots!("mechanisms":
        cassie_gepetto,
        cassie_leg,
        coop_arms_contacts,
        coop_arms_rigid,
        delta,
        delta_gepetto,
        five_bar,
        five_bar_gepetto,
        four_bar,
        four_bar_onshape,
        geared_five_bar,
        panda,
        planar_gough_stewart,
        robotiq_2f85,
        six_bar_watt,
        slider_crank,
        stewart_gough_6ups,
    );
}

/// The modules of `generated-tests/fixtures/`.
pub mod fixtures {
    snapshots!("fixtures":
        clavel_delta,
        five_bar_spatial,
        five_bar_tilted,
        four_bar_calibrated,
        four_bar_far_home,
        four_bar_triad,
        jansen_leg,
        parallel_gripper,
        rssr_ball_ball,
        rssr_linkage,
        rssr_short_coupler,
        scotch_yoke,
        spherical_5r,
        three_rps,
        watt_ii_six_bar,
    );
}

/// The mobile robots of `mechanisms/mobile/`.
pub mod mobile {
    snapshots!("mobile": car_like, differential_drive, mobile_manipulator, unicycle);
}

/// Every `.rs` file of `snapshots/` is compiled here, and every module here
/// has its file.
#[test]
fn every_snapshot_file_is_compiled() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("snapshots");
    for (folder, files) in [
        ("mechanisms", mechanisms::FILES),
        ("fixtures", fixtures::FILES),
        ("mobile", mobile::FILES),
    ] {
        let mut on_disk: Vec<String> = std::fs::read_dir(dir.join(folder))
            .expect("snapshots/")
            .filter_map(|e| {
                let p = e.ok()?.path();
                (p.extension()? == "rs")
                    .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))?
            })
            .collect();
        on_disk.sort();
        let mut compiled: Vec<String> = files.iter().map(|s| s.to_string()).collect();
        compiled.sort();
        assert_eq!(on_disk, compiled, "snapshots/{folder}");
    }
    // The modules are the generated code: one of each kind, used.
    assert_eq!(mechanisms::four_bar::four_bar::N, 4);
    assert_eq!(mobile::unicycle::unicycle::N_INPUTS, 2);
}
