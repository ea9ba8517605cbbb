//! The committed snapshots of `snapshots/`, compiled (and linted by clippy)
//! with this crate: each file is one generated module as `mechgen generate`
//! writes it, checked against the generator by `tests/generated_source.rs`.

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
        coop_arms_contacts,
        coop_arms_rigid,
        delta,
        five_bar,
        four_bar,
        panda,
        planar_gough_stewart,
        six_bar_watt,
        slider_crank,
        stewart_gough_6ups,
    );
}

/// The modules of `generated-tests/fixtures/`.
pub mod fixtures {
    snapshots!("fixtures":
        clavel_delta,
        four_bar_calibrated,
        four_bar_far_home,
        rssr_linkage,
        watt_ii_six_bar,
    );
}

/// The mobile robots of `mechanisms/mobile/`.
pub mod mobile {
    snapshots!("mobile": car_like, differential_drive, mobile_manipulator, unicycle);
}
