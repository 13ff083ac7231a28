# The global car parked (brakes on, neutral, engine off), a pitch torque
# pulse on the body (a triangle, 3000 N m peak at 0.1 s, over by 0.15 s),
# then its free response (modes_global_car.py: the body's bounce and pitch
# against `sidcar modes`). Its t = 0 inputs are the modes' (brakes on).
duration: 4.0
dt: 1.0e-4
inputs:
  brake: [[0, 1]]
  torque.body.y: [[0, 0], [0.05, 0], [0.1, 3000], [0.15, 0]]
