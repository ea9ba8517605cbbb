format: 1
name: six_bar_watt
description: >-
  Planar Watt II six-bar: a crank-rocker four-bar (crank at A, rocker at D)
  whose rocker is a ternary link driving a second four-bar (output rocker at
  F). Two loops, each an RRR dyad once the one before is solved: closed form
  in sequence (Remark 2).
space: planar
parameters:
  a: 0.4                       # crank AB
  b: 1.2                       # coupler BC
  c: 0.9                       # rocker DC
  d: 1.0                       # ground AD
  alpha: 0.9                   # angle of DC' from DC on the ternary link
  c2: 0.6                      # DC'
  f: 1.3                       # second coupler C'E
  g: 0.8                       # output rocker FE
  xf: 2.2                      # ground AF
joints:
  theta1: { type: revolute, actuated: true, home: 1.2 }
  theta2: { type: revolute, home: 1.3031 }   # the ternary rocker at D
  theta3: { type: revolute, home: -0.7747 }  # coupler at B
  theta5: { type: revolute, home: -1.9981 }  # second coupler at C'
  theta6: { type: revolute, home: 1.9309 }   # output rocker at F
chains:
  crank:
    - joint: theta1
    - translate: [a, 0]
    - joint: theta3
    - translate: [b, 0]
  rocker:
    - translate: [d, 0]
    - joint: theta2
    - translate: [c, 0]
  ternary:
    - translate: [d, 0]
    - joint: theta2
    - rotate: alpha
    - translate: [c2, 0]
    - joint: theta5
    - translate: [f, 0]
  output:
    - translate: [xf, 0]
    - joint: theta6
    - translate: [g, 0]
closures:
  - chains: [crank, rocker]
    constrain: position
  - chains: [ternary, output]
    constrain: position
end_effector: output
task: [phi]
