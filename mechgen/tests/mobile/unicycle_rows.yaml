# The unicycle written as an explicit Pfaffian row (no wheels): Ã by elimination.
format: 1
name: unicycle_rows
space: planar
mobile_base:
  home: [0, 0, 0.2]
  constraints:
    - [-sin(phi), cos(phi), 0]
