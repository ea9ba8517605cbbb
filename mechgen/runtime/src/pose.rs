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
/// script, by mechanism name: `mechgen_runtime::include_mechanism!("four_bar");`
/// defines `mod four_bar`.
#[macro_export]
macro_rules! include_mechanism {
    ($name:literal) => {
        include!(concat!(env!("OUT_DIR"), "/", $name, ".rs"));
    };
}
