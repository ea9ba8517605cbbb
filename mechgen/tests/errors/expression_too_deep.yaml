# An expression nested deeper than the expression reader accepts.
# expect: 8:70
format: 1
name: deep
space: planar
parameters:
  ok: 1
  a: "((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((1))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))"
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
