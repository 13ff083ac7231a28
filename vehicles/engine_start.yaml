# engine_start: vehicles/powertrain.urdf from rest: the starter engages at
# 0.1 s and cranks (about 200 rpm), fuel and ignition come on at 0.3 s (the
# engine fires once the crank turns faster than the firing speed, 150 rpm),
# the idle governor runs it up to 800 rpm; the starter is released at 0.8 s
# (its freewheel has overrun long before) and the engine idles to 2.5 s.
duration: 2.5
dt: 1.0e-4
inputs:
  starter: {interp: step, points: [[0, 0], [0.1, 1], [0.8, 0]]}
  fuel: {interp: step, points: [[0, 0], [0.3, 1]]}
  throttle: [[0, 0]]
