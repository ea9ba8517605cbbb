# Baxter's two arms holding one object with a rigid grasp (paper Sec. 4, H = 0),
# straight from the vendored URDF: the import gives the chains `left_gripper`
# and `right_gripper` (sharing `torso`), this file adds the object and the
# closure, and makes six joints of the right arm passive (the overrides), so
# that n_p = r = 6 and the right arm follows the left through the closure.
format: 1
name: baxter_grasp
description: Baxter (imported from baxter.urdf) holding an object with both grippers
space: spatial
imports:
  - urdf: baxter.urdf
    tips: [left_gripper, right_gripper]
    home: { left_s0: 0.463199, left_s1: -0.042764, left_e0: -0.404168, left_e1: 1.618381, left_w0: -0.288199, left_w1: 1.42799, left_w2: -0.917817, right_w2: 0.80746 }
overrides:
  right_s0: { actuated: false, home: -0.4051465544 }
  right_s1: { actuated: false, home: 0.0873737875 }
  right_e0: { actuated: false, home: 0.426067909 }
  right_e1: { actuated: false, home: 1.8141688488 }
  right_w0: { actuated: false, home: 0.37479678 }
  right_w1: { actuated: false, home: 1.1242683602 }
parameters:
  reach: 0.15                  # gripper to the object frame, along the gripper's z axis
chains:
  object_left:
    - include: left_gripper
    - translate: [0, 0, reach]
  object_right:
    - include: right_gripper
    - translate: [0, 0, reach]
    - rotate: { axis: x, angle: pi }   # the same frame, seen from the other gripper
closures:
  - chains: [object_left, object_right]
    constrain: pose
end_effector: object_left
