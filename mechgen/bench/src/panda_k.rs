//! The Panda through the `k` crate (openrr), loaded from the same URDF
//! (`mechanisms/urdf/panda_arm.urdf`, vendored with its licence note): forward kinematics and the 6×7 geometric
//! Jacobian. The URDF's `panda_joint8` is the fixed flange joint (z + 0.107),
//! so the serial chain ends at the same frame as the generated `panda`
//! module's end frame (the flange).

use std::path::PathBuf;

/// The URDF vendored in the repository (`mechanisms/urdf/`), or at
/// `$MECHGEN_PANDA_URDF`.
pub fn urdf_path() -> PathBuf {
    if let Ok(p) = std::env::var("MECHGEN_PANDA_URDF") {
        return PathBuf::from(p);
    }
    mechgen_test_support::mechanisms_dir().join("urdf/panda_arm.urdf")
}

pub struct PandaK {
    pub arm: k::SerialChain<f64>,
}

impl PandaK {
    pub fn load() -> Result<PandaK, String> {
        let path = urdf_path();
        let chain = k::Chain::<f64>::from_urdf_file(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let end = chain
            .find("panda_joint8")
            .ok_or("panda_joint8 (the flange) not in the URDF")?;
        let arm = k::SerialChain::from_end(end);
        if arm.dof() != 7 {
            return Err(format!("expected 7 joints, found {}", arm.dof()));
        }
        Ok(PandaK { arm })
    }

    /// Forward kinematics and Jacobian at `q`, as a user of `k` writes it:
    /// the end pose (position, rotation rows) and J (6×7, row-major).
    pub fn fk_and_jacobian(&self, q: &[f64; 7]) -> ([f64; 3], [[f64; 3]; 3], [[f64; 7]; 6]) {
        self.arm.set_joint_positions_unchecked(q);
        let t = self.arm.end_transform();
        let j = k::jacobian(&self.arm);
        let p = t.translation.vector;
        let r = t.rotation.to_rotation_matrix();
        let m = r.matrix();
        let mut rot = [[0.0; 3]; 3];
        for (i, row) in rot.iter_mut().enumerate() {
            for (c, e) in row.iter_mut().enumerate() {
                *e = m[(i, c)];
            }
        }
        let mut jac = [[0.0; 7]; 6];
        for (i, row) in jac.iter_mut().enumerate() {
            for (c, e) in row.iter_mut().enumerate() {
                *e = j[(i, c)];
            }
        }
        ([p[0], p[1], p[2]], rot, jac)
    }

    /// Forward kinematics only.
    pub fn fk(&self, q: &[f64; 7]) -> [f64; 3] {
        self.arm.set_joint_positions_unchecked(q);
        let t = self.arm.end_transform();
        let p = t.translation.vector;
        [p[0], p[1], p[2]]
    }
}
