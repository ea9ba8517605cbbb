# A Pfaffian row with two entries where θ = [x, y, phi] has three.
# expect: 9:7
format: 1
name: rolling
space: planar
mobile_base:
  constraints:
    - [-sin(phi), cos(phi), 0]
    - [cos(phi), sin(phi)]
