# A constructed integrable case: d(x + y cos(phi)) = 0 written as a Pfaffian
# row; Frobenius must find Δ involutive (holonomic).
format: 1
name: integrable
space: planar
mobile_base:
  home: [0, 1, 0.3]
  constraints:
    - [1, cos(phi), -y * sin(phi)]
