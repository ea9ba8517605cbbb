//! `Builder::urdf` and `Builder::mjcf`: a module straight from a URDF or an
//! MJCF model (no YAML written), and a broken one as one `BuildError::Invalid`
//! with its line.

use mechgen::BuildError;
use mechgen::{MjcfOptions, UrdfOptions};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn robot() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/urdf/two_links.urdf")
}

fn options() -> UrdfOptions {
    UrdfOptions {
        tips: vec!["tool".into()],
        ..Default::default()
    }
}

#[test]
fn a_module_is_generated_from_a_urdf() {
    let out = scratch("builder_urdf");
    let written = mechgen::Builder::new()
        .quiet()
        .urdf(robot(), options())
        .out_dir(&out)
        .compile()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(written, vec![out.join("test_bot.rs")]);
    let code = std::fs::read_to_string(&written[0]).unwrap();
    assert!(
        code.contains("pub mod test_bot"),
        "{}",
        &code[..400.min(code.len())]
    );
    assert!(code.contains(
        "pub const JOINT_NAMES: [&str; N] = [\"shoulder_pitch\", \"elbow\", \"slide\"];"
    ));
    // the same bytes as generating the imported YAML
    let yaml = mechgen::import_urdf(
        &written[0].display().to_string(),
        &std::fs::read_to_string(robot()).unwrap(),
        &options(),
    )
    .unwrap();
    let m = mechgen::parse_mechanism("x.yaml", &yaml).unwrap();
    let direct = mechgen::generate(&m).unwrap().source;
    let body = |s: &str| {
        s.lines()
            .filter(|l| !l.starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&direct), body(&code));
}

#[test]
fn a_broken_urdf_is_one_error_with_its_line() {
    let dir = scratch("builder_urdf_broken");
    let path = dir.join("broken.urdf");
    let text = std::fs::read_to_string(robot())
        .unwrap()
        .replace("type=\"continuous\"", "type=\"contnuous\"");
    std::fs::write(&path, text).unwrap();
    let result = mechgen::Builder::new()
        .quiet()
        .urdf(&path, options())
        .out_dir(&dir)
        .compile();
    match result {
        Err(BuildError::Invalid(d)) => {
            let shown = d.to_string();
            assert!(
                shown.contains("joint `elbow` has an unknown type `contnuous`"),
                "{shown}"
            );
            assert!(shown.contains("broken.urdf:19:3"), "{shown}");
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
}

/// A two-hinge arm with a slide, in MJCF (degrees, a `ref`, a site tip).
const MJCF_ARM: &str = r#"<mujoco model="mj arm">
  <worldbody>
    <body name="upper" pos="0 0 0.3">
      <joint name="shoulder" axis="0 1 0" range="-90 90"/>
      <body name="fore" pos="0.4 0 0" euler="0 0 30">
        <joint name="elbow" axis="0 0 1" ref="10"/>
        <body name="tip" pos="0.3 0 0">
          <joint name="reach" type="slide" axis="1 0 0" range="0 0.1"/>
          <site name="tool" pos="0.05 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="shoulder"/><motor joint="elbow"/><motor joint="reach"/></actuator>
</mujoco>
"#;

#[test]
fn a_module_is_generated_from_an_mjcf_model_and_a_broken_one_is_refused() {
    let dir = scratch("builder_mjcf");
    let path = dir.join("arm.xml");
    std::fs::write(&path, MJCF_ARM).unwrap();
    let options = MjcfOptions {
        tips: vec!["tool".into()],
        ..Default::default()
    };
    let written = mechgen::Builder::new()
        .quiet()
        .mjcf(&path, options.clone())
        .out_dir(&dir)
        .compile()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(written, vec![dir.join("mj_arm.rs")]);
    let code = std::fs::read_to_string(&written[0]).unwrap();
    assert!(
        code.contains("pub const JOINT_NAMES: [&str; N] = [\"shoulder\", \"elbow\", \"reach\"];")
    );
    std::fs::write(&path, MJCF_ARM.replace("type=\"slide\"", "type=\"slider\"")).unwrap();
    match mechgen::Builder::new()
        .quiet()
        .mjcf(&path, options)
        .out_dir(&dir)
        .compile()
    {
        Err(BuildError::Invalid(d)) => {
            let shown = d.to_string();
            assert!(
                shown.contains("joint `reach` has an unknown type `slider`"),
                "{shown}"
            );
            assert!(shown.contains("arm.xml:8:11"), "{shown}");
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn a_urdf_with_loops_is_generated_with_its_mounted_home() {
    let out = scratch("builder_urdf_loops");
    let gepetto = Path::new(env!("CARGO_MANIFEST_DIR")).join("../mechanisms/gepetto/robots");
    let options = UrdfOptions {
        tips: vec!["effector".into()],
        loops: Some(gepetto.join("5bar_linkage.yaml")),
        ..Default::default()
    };
    let written = mechgen::Builder::new()
        .quiet()
        .urdf(gepetto.join("5bar_linkage.urdf"), options.clone())
        .out_dir(&out)
        .compile()
        .unwrap_or_else(|e| panic!("{e}"));
    let code = std::fs::read_to_string(&written[0]).unwrap();
    // HOME is the mounted configuration that the import wrote (not the URDF's neutral zeros)
    let text = std::fs::read_to_string(gepetto.join("5bar_linkage.urdf")).unwrap();
    let imported = mechgen::import_urdf_with_notes("5bar_linkage.urdf", &text, &options).unwrap();
    let m = mechgen::parse_mechanism("x.yaml", &imported.yaml).unwrap();
    let mot1 = m.joints.iter().find(|j| j.name == "mot1").unwrap().home;
    assert!(mot1.abs() > 1e-3, "{mot1}");
    let at = code.find("pub const HOME").expect("HOME");
    let home = &code[at..at + code[at..].find("];").unwrap()];
    assert!(home.contains(&format!("{mot1:?},")), "{home} has {mot1:?}");
    assert!(
        imported.notes.iter().any(|n| n.contains("moved: `")),
        "{:?}",
        imported.notes
    );
}
