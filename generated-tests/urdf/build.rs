//! Generates the vendored robots straight from their URDF (no committed YAML),
//! as a controller's build.rs would, and the two-arm grasp overlay that imports
//! the Baxter URDF.

use mechgen::UrdfOptions;

/// (URDF file in ../../mechanisms/urdf, tip links).
pub const ROBOTS: &[(&str, &[&str])] = &[
    ("panda_arm.urdf", &["panda_link8"]),
    ("ur5_robot.urdf", &["tool0"]),
    ("tiago.urdf", &["arm_tool_link"]),
    ("baxter.urdf", &["left_gripper", "right_gripper"]),
    // the right finger mimics the left one's joint (a coupled joint)
    (
        "panda.urdf",
        &["panda_hand", "panda_leftfinger", "panda_rightfinger"],
    ),
];

fn main() {
    let mut builder = mechgen::Builder::new();
    for (file, tips) in ROBOTS {
        let options = UrdfOptions {
            tips: tips.iter().map(|t| t.to_string()).collect(),
            ..Default::default()
        };
        builder = builder.urdf(format!("../../mechanisms/urdf/{file}"), options);
    }
    let result = builder
        .mechanism("../../mechanisms/urdf/baxter_grasp.yaml")
        .index("robots.rs")
        .compile();
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
