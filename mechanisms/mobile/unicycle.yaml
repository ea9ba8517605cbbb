format: 1
name: unicycle
description: A unicycle, one wheel rolling without slipping (paper Sec. 5)
space: planar
parameters:
  r: 0.3
mobile_base:
  home: [0, 0, 0]                    # x, y, phi of the body
  wheels:
    wheel: { kind: fixed, position: [0, 0], orientation: 0, radius: r }
  tracking_point: { frame: body, position: [0.4, 0] }
