format: 1
name: differential_drive
description: Differential-drive robot, two driven wheels on one axle and a castor
space: planar
parameters:
  r: 0.05          # wheel radius
  b: 0.15          # half the axle length
mobile_base:
  home: [0, 0, 0]
  wheels:
    left:   { kind: fixed, position: [0, b], orientation: 0, radius: r }
    right:  { kind: fixed, position: [0, -b], orientation: 0, radius: r }
    castor: { kind: caster, position: [-0.2, 0], offset: 0.03, radius: 0.02 }
  tracking_point: { frame: body, position: [0.2, 0] }   # the point ahead of the axle
