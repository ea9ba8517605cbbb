//! Wheeled mobile robots and other nonholonomic systems (paper Sec. 5): a
//! file with `wheels:` or Pfaffian `constraints:` is a [`MobileRobot`]
//! (read by [`parse_file`]), its model in the IR is a [`MobileModel`]
//! (the Pfaffian A(θ) of A(θ) θ̇ = 0 and a basis Ã(θ) of its null space,
//! eq. 63: θ̇ = Ã(θ) u), [`report`] is what `mechgen check` says of it
//! (mobility, steerability, accessibility rank through Lie brackets), and
//! [`generate_mobile`] writes its module.

pub use crate::analysis::nonholonomic::{accessibility, bracket, report, Accessibility, Report};
pub use crate::codegen::nonholonomic::{generate_mobile, generate_mobile_tokens};
pub use crate::frontend::wheels::{parse_file, Parsed};
pub use crate::ir::nonholonomic::{build, samples, values, Construction, MobileModel};
pub use crate::model::mobile::MobileRobot;

/// Whether a file's top level has a `mobile_base` field (so that its
/// problems are those of a mobile robot). False when the text is not YAML.
pub fn is_mobile_file(text: &str) -> bool {
    crate::frontend::yaml::parse_yaml(text)
        .is_ok_and(|root| crate::frontend::wheels::is_mobile(&root))
}
