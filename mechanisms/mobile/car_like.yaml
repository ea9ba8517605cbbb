format: 1
name: car_like
description: Car-like robot as a kinematic bicycle, rear axle fixed, front wheel steered
space: planar
parameters:
  wheelbase: 1.2
  r: 0.3
mobile_base:
  home: [0, 0, 0]
  wheels:
    rear:  { kind: fixed, position: [0, 0], radius: r }
    front: { kind: steered, position: [wheelbase, 0], radius: r, home: 0, limits: [-0.7, 0.7] }
  tracking_point: { frame: front, position: [0.5, 0] }  # ahead of the front wheel, along it
