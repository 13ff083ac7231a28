"""sidcar modes on vehicles/global_car.urdf (issue 18), the one test that
runs the car's modes.

1. The powertrain on its four mounts in the body: the car settled with
   startup_flat.yaml's inputs at t = 0 (neutral, brakes on), every body
   outside the block's mechanism held (--isolate); the drivetrain's free
   angles in neutral and the half-shafts' twist references are motions of
   zero frequency (--free-ok), the modes up to 30 Hz the mounts' (the
   drivetrain's torsion is above 100 Hz). Six modes whose energy shares
   sum to 1, the group's mass and torque roll axis against the URDF's
   links under the block (urdf_inertia.py, the zero configuration turned
   as the block stands), the idle firing frequency's distance from every
   mode.
2. The car on its tires, parked (brakes on: the hubs locked, as a held
   brake is), the shock absorbers' curves zeroed: its body bounce and
   pitch modes against the simulator's own free response after a pitch
   torque pulse (car_pitch_pulse.yaml), fitted from the body's fore-aft,
   heave and pitch; once with every SID loss zeroed (the undamped
   frequencies) and once with the car's own (the damped ones). And
   against the classic two-DOF bounce/pitch model computed here from the
   URDF (ride rates with the tires in series).
Usage: modes_global_car.py SIDCAR SOURCE_DIR WORK_DIR"""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from urdf_inertia import Urdf  # noqa: E402
from car_ride import check_car_ride  # noqa: E402

SIDCAR, SRC, WORK = sys.argv[1:4]
CAR = os.path.join(SRC, "vehicles", "global_car.urdf")
failed = 0


def check(cond, what):
    global failed
    print(("ok   " if cond else "FAIL ") + what)
    failed += 0 if cond else 1


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
out = os.path.join(WORK, "car")
p = subprocess.run([SIDCAR, "modes", CAR, "--body", "block", "--scenario",
                    os.path.join(SRC, "vehicles", "startup_flat.yaml"),
                    "--isolate", "--free-ok", "--max-hz", "30", "--output",
                    out], capture_output=True, text=True)
print(p.stdout)
check(p.returncode == 0, "sidcar modes exit %d %s" % (p.returncode, p.stderr))
with open(os.path.join(out, "modes.json")) as f:
    res = json.load(f)
check(len(res["modes"]) == 6, "six modes (%d)" % len(res["modes"]))
for m in res["modes"]:
    check(abs(sum(m["ked"]) - 1) < 1e-9,
          "mode %d (%.3f Hz): energy shares sum to 1, largest %.1f %%" %
          (m["mode"], m["f_undamped_hz"], 100 * max(m["ked"])))

u = Urdf(CAR)
children = {}
for j in u.joints.values():
    children.setdefault(j.find("parent").get("link"), []).append(
        j.find("child").get("link"))
group, todo = [], ["block"]
while todo:
    n = todo.pop()
    group.append(n)
    todo += children.get(n, [])
mass, com, inertia = u.inertia(group)
check(abs(res["mass"] - mass) < 1e-6 * mass,
      "powertrain mass %.6g kg (URDF links under the block: %.6g)" %
      (res["mass"], mass))
Rb = np.array(res["body_rotation"]).reshape(3, 3)
_, Rblock = u.pose["block"]
R = Rb @ Rblock.T  # the zero configuration turned as the block stands
e = R @ u.joint_axis_world("crank")
tra = np.linalg.solve(R @ inertia @ R.T, e)
t = np.array(res["torque_roll_axis"]["axis"])
d = math.degrees(math.acos(min(1.0, abs(t @ tra) / np.linalg.norm(tra))))
check(d < 0.1, "TRA %.4f deg from I^-1 e_crank of the links (TRA %.3f deg "
      "from the crank)" % (d, res["torque_roll_axis"]["angle_deg"]))
for m in res["modes"]:
    check(abs(m["firing_minus_f_hz"] - (res["firing_hz"] - m["f_undamped_hz"]))
          < 1e-6, "mode %d: firing %.3f Hz - f = %.3f Hz" %
          (m["mode"], res["firing_hz"], m["firing_minus_f_hz"]))

check_car_ride(SIDCAR, SRC, WORK, check)

print("%d failed" % failed)
sys.exit(1 if failed else 0)
