//! Poses returned by generated forward kinematics (eq. 1).

/// Planar or spatial motion; the `SPACE` constant of a generated module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// Motion in the xy-plane, posture `[x, y, phi]`.
    Planar,
    /// Position and rotation, twist `[vx, vy, vz, wx, wy, wz]`.
    Spatial,
}

/// A planar pose: origin `(x, y)` and the angle `phi` of the frame (the angle
/// sum along the chain, not wrapped).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose2<T> {
    /// x of the origin.
    pub x: T,
    /// y of the origin.
    pub y: T,
    /// Orientation, radians.
    pub phi: T,
}

/// A spatial pose: origin and rotation matrix (rows), in the base frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose3<T> {
    /// Origin of the frame.
    pub position: [T; 3],
    /// R: the frame's axes as columns, stored as rows `[[r11, r12, r13], …]`.
    pub rotation: [[T; 3]; 3],
}

/// Include a module that `mechgen::Builder` wrote to `OUT_DIR` from a build
/// script, by mechanism name (the file's `name:`):
/// `mechgen_runtime::include_mechanism!("four_bar");` defines `mod four_bar`.
///
/// The builder declares every module it wrote to the compiler
/// (`cfg(mechgen_module = "NAME")`, and their list in `MECHGEN_MODULES`), so
/// a name it did not write (a file stem, a typo) is a compile error that names
/// the modules it did write, instead of a missing file in `OUT_DIR`.
#[macro_export]
macro_rules! include_mechanism {
    ($name:literal) => {
        #[cfg(mechgen_module = $name)]
        include!(concat!(env!("OUT_DIR"), "/", $name, ".rs"));
        #[cfg(not(mechgen_module = $name))]
        compile_error!(concat!(
            "include_mechanism!(",
            stringify!($name),
            "): mechgen::Builder wrote no module of that name; the modules it wrote: ",
            env!("MECHGEN_MODULES"),
            " (a module is named by its file's `name:`, not by the file name)"
        ));
    };
}
