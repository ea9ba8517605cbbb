//! `mechgen format` (also `mechgen help format`): where the format reference
//! is, and a one-screen summary of it.

/// The summary, printed as is; its example is a complete file (tested).
pub const SUMMARY: &str = "\
The mechanism format, version 1: one YAML file per mechanism.
Reference: docs/format.md in the mechgen repository (every key, element,
function and convention, with a checked example of each); the method and its
equation numbers: docs/method.md; `mechgen eval` output: docs/eval-json.md.

  format: 1                      # required
  name: two_link                 # snake_case: the generated module's name
  space: planar                  # planar [x, y, phi] | spatial [x, y, z, rx, ry, rz]
  parameters: { l1: 0.5, l2: 0.4 }   # numbers or expressions, SI units
  joints:                        # declaration order = joint vector order
    q1: { type: revolute, actuated: true, limits: [-pi, pi], home: 0.3 }
    q2: { type: revolute, actuated: true, home: deg(45) }
  chains:                        # base frame -> end frame, left to right
    arm:
      - joint: q1
      - translate: [l1, 0]
      - joint: q2
      - translate: [l2, 0]
  end_effector: arm              # the task frame's chain
  task: [x, y]                   # controlled components (default: all)

joints     type: revolute | prismatic | universal (NAME_x, NAME_y) |
           spherical (NAME_x, NAME_y, NAME_z); actuated: true | false (default);
           axis: x | y | z | [ax, ay, az] (revolute z, prismatic x by default);
           limits: [lo, hi]; home (required for passive joints);
           mimic: { joint: MASTER, multiplier: k, offset: c } (a coupled
           joint, k * MASTER + c, not in the joint vector; no actuated/home)
elements   translate: [x, y] | [x, y, z]; rotate: angle (planar) |
           { rpy: [r, p, y] } (R = Rz(y) Ry(p) Rx(r)) | { axis: A, angle: a } |
           { z_along: [dx, dy, dz] }; origin: { xyz: [...], rpy: [...] };
           joint: NAME; include: CHAIN (its elements, the same joints)
closures   - chains: [a, b, ...]; constrain: pose (default) | position
repeat     - for: { i: 1..6 }  (or [1, 2, 4]); joints/chains with {i} in names
parameters l1: 1.2 | l2: l1 / 2 | b: [deg(15), ...] read as b[i] |
           k: { value: 0.6, runtime: true } (stays a parameter of the code)
expressions + - * / ^ ( ), pi, sqrt sin cos tan asin acos atan2(y, x) deg(v);
           quote them in [...] when they hold a comma or brackets
home       a configuration near an assembled one: passive values are polished
           (Levenberg-Marquardt) and the assembled home is the generated HOME
twists     [v; w]: task-frame origin velocity and angular velocity in base axes
           (Pinocchio LOCAL_WORLD_ALIGNED); planar [xdot, ydot, phidot]
";
