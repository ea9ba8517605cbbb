# mechanism_fuzz case 0x9b9024a75f5e534c: passive joints and no closure (r = 0);
# `eval` computed the SVD of an empty J_cp and panicked in nalgebra.
format: 1
name: fuzz
space: planar
joints:
  j1: { type: revolute, actuated: false, home: -1.1466011008899455 }
  j2: { type: revolute, actuated: false, home: -0.5431340947143396 }
  j3: { type: revolute, actuated: true, home: -0.155 }
chains:
  c1:
    - { rotate: 1.061 }
    - { joint: j1 }
    - { translate: [1.279, -0.808] }
    - { joint: j2 }
    - { joint: j3 }
