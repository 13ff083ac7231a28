# bad: an initial speed for a model with no tires (powertrain.urdf)
# line: 4
# expect: initial_speed: the model has no vehicle to roll
initial_speed: 10
