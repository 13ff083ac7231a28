"""sidcar modes (issue 18, docs/modes.md) against solutions computed here:

- the mount rig's six undamped frequencies within 0.1 % of the
  eigen-solution of M and K from the URDF (mount_rig_model.py), with the
  gravity preload term; without it at least one mode is farther than that
  (the term is in the simulator, and so in the linearisation);
- its torque roll axis within 0.1 deg of I^-1 e_crank for two crank axes;
- its damped frequencies within 0.5 % of the free response the simulator
  gives after a sine burst at each mode, and the damping ratio within 10 %
  of that response's logarithmic decrement over its first 4 cycles (the
  burst a wrench along the mode's modal force M phi_k: it drives that
  mode alone), for every mode whose response is that mode alone (the
  others' modal coordinates under 0.1 of it: the rig's tracking law is a
  complex stiffness for a channel moving at one frequency); with the
  paper's law, the modes under its mean-loop limit (docs/sid.md: its mean
  is unstable for tg omega / 2 > omega_1 + omega_2); the others printed;
- the powertrain (vehicles/powertrain.urdf, crank locked): six modes whose
  energy shares sum to 1, the TRA within 0.1 deg of I^-1 e_crank of all
  its links (urdf_inertia.py), the firing frequency's distance;
- modes.json the same bytes from two runs.
Usage: modes_test.py SIDCAR SOURCE_DIR WORK_DIR"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mount_rig_model import MountRig, rotation  # noqa: E402
from urdf_inertia import Urdf  # noqa: E402

SIDCAR, SRC, WORK = sys.argv[1:4]
RIG = os.path.join(SRC, "vehicles", "mount_rig.urdf")
POWERTRAIN = os.path.join(SRC, "vehicles", "powertrain.urdf")
failed = 0


def check(cond, what):
    global failed
    print(("ok   " if cond else "FAIL ") + what)
    failed += 0 if cond else 1


def modes(urdf, out, *args):
    subprocess.run([SIDCAR, "modes", urdf, "--output", out] + list(args),
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "modes.json")) as f:
        return json.load(f)


def angle_deg(a, b):
    a, b = np.asarray(a), np.asarray(b)
    c = abs(a @ b) / np.linalg.norm(a) / np.linalg.norm(b)
    return math.degrees(math.acos(min(1.0, c)))


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
rig = MountRig(RIG)

# -- undamped frequencies against the test's own eigen-solution ----------
res = modes(RIG, os.path.join(WORK, "rig"), "--body", "block",
            "--crank-axis", "0,1,0")
f_tool = np.array([m["f_undamped_hz"] for m in res["modes"]])
f_pre, shapes = rig.modes(preload=True)
f_nopre, _ = rig.modes(preload=False)
check(len(f_tool) == 6, "mount rig: six modes (%d)" % len(f_tool))
err_pre = np.abs(f_tool / f_pre - 1)
err_nopre = np.abs(f_tool / f_nopre - 1)
for k in range(6):
    print("  mode %d: %.5f Hz, own solution %.5f (%.4f %%), without the "
          "preload term %.5f (%.4f %%)" % (k + 1, f_tool[k], f_pre[k],
                                           100 * err_pre[k], f_nopre[k],
                                           100 * err_nopre[k]))
check(err_pre.max() < 1e-3, "undamped within 0.1 %% of M, K with the preload "
      "term (worst %.4f %%)" % (100 * err_pre.max()))
check(err_nopre.max() > 1e-3, "without the preload term a mode is farther "
      "than 0.1 %% (%.3f %%): the term counts" % (100 * err_nopre.max()))
for m in res["modes"]:
    check(abs(sum(m["ked"]) - 1) < 1e-9 and min(m["ked"]) > -1e-6,
          "mode %d: energy shares sum to 1" % m["mode"])

# -- the torque roll axis: I^-1 e_crank, the inertia turned as the block
# stands at rest (its static rotation from the same linear solution) -----
rot = rotation(rig.static_deflection()[3:])
for axis in ([0, 1, 0], [1, 0, 1]):
    r = modes(RIG, os.path.join(WORK, "rig_tra"), "--body", "block",
              "--crank-axis", ",".join(str(v) for v in axis))
    e = rot @ np.array(axis, float)
    tra = np.linalg.solve(rot @ rig.inertia @ rot.T, e)
    d = angle_deg(r["torque_roll_axis"]["axis"], tra)
    check(d < 0.1, "crank axis %s: TRA %.5f deg from I^-1 e (%s)" %
          (axis, d, np.round(tra / np.linalg.norm(tra), 5)))

# -- the elastic centre: the mounts' stiffness at rest (no preload term)
# moved to a point P = COM + p, K_P = T^T K T with T = [[1, [p]x], [0, 1]];
# its coupling block A [p]x + B is symmetric at the centre: solved here by
# least squares over the three components of its skew part ---------------
q0 = rig.static_deflection()
K = rig.elastic(rot)
A, B = K[:3, :3], K[:3, 3:]


def skew_part(p):
    C = A @ np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]]) + B
    return np.array([C[2, 1] - C[1, 2], C[0, 2] - C[2, 0], C[1, 0] - C[0, 1]])


c0 = skew_part(np.zeros(3))
L = np.column_stack([skew_part(np.eye(3)[i]) - c0 for i in range(3)])
p_centre = np.linalg.lstsq(L, -c0, rcond=None)[0]
centre = rig.com + q0[:3] + p_centre
ec = res["elastic_centre"]
d = np.linalg.norm(np.array(ec["point"]) - centre)
check(d < 1e-4, "elastic centre %s m, %.2g m from the test's %s" %
      (np.round(ec["point"], 5), d, np.round(centre, 5)))
u = np.linalg.solve(K, np.array([0, 0, 0, *(rot @ [0, 1, 0])]))[3:]
d = angle_deg(ec["roll_axis"], u)
check(d < 0.01, "elastic roll axis %.4f deg from the rotation K^-1 [0; e]"
      % d)

# -- deterministic ---------------------------------------------------------
modes(RIG, os.path.join(WORK, "rig2"), "--body", "block", "--crank-axis",
      "0,1,0")
with open(os.path.join(WORK, "rig", "modes.json"), "rb") as a, \
        open(os.path.join(WORK, "rig2", "modes.json"), "rb") as b:
    check(a.read() == b.read(), "modes.json byte-identical between runs")


# -- damped modes against the simulator's free response -------------------
def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def response(path):
    """Time and the block's (dp, dtheta) against t = 0, world axes."""
    with open(path) as f:
        rows = list(csv.reader(f))
    d = np.array([[float(x) for x in r] for r in rows[1:]])
    t, p, q = d[:, 0], d[:, 1:4], d[:, 4:8]
    q0c = q[0] * np.array([1, -1, -1, -1])
    X = np.zeros((len(t), 6))
    for i in range(len(t)):
        dq = qmul(q[i], q0c)
        dq = -dq if dq[0] < 0 else dq
        X[i, :3] = p[i] - p[0]
        X[i, 3:] = 2 * dq[1:]
    return t, X


def free_decay(t, y, cycles):
    """Frequency [Hz] from the zero crossings and damping ratio from the
    logarithmic decrement of the half-cycle amplitudes (mean of two
    successive peaks: a slow shift of the mean cancels) over `cycles`."""
    zc = [t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
          for i in range(len(y) - 1) if y[i] * y[i + 1] < 0]
    zc = zc[:2 * cycles + 1]
    period = 2 * (zc[-1] - zc[0]) / (len(zc) - 1)
    peaks, times = [], []
    for a, b in zip(zc[:-1], zc[1:]):
        s = (t > a) & (t < b)
        i = np.argmax(np.abs(y[s]))
        peaks.append(abs(y[s][i]))
        times.append(t[s][i])
    amp = [(a + b) / 2 for a, b in zip(peaks[:-1], peaks[1:])]
    mid = [(a + b) / 2 for a, b in zip(times[:-1], times[1:])]
    sigma = -np.polyfit(mid, np.log(amp), 1)[0]
    wd = 2 * math.pi / period
    return 1 / period, sigma / math.hypot(sigma, wd)


def decrement_per_cycle(t, y, cycles):
    """The damping ratio of each cycle: the log decrement of the half-cycle
    amplitudes (as free_decay's) one period apart, cycle by cycle."""
    zc = [t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
          for i in range(len(y) - 1) if y[i] * y[i + 1] < 0][:2 * cycles + 1]
    peaks = [np.max(np.abs(y[(t > a) & (t < b)])) for a, b in zip(zc[:-1], zc[1:])]
    amp = [(a + b) / 2 for a, b in zip(peaks[:-1], peaks[1:])]
    d = [math.log(amp[i] / amp[i + 2]) for i in range(0, len(amp) - 2, 2)]
    return [v / math.hypot(v, 2 * math.pi) for v in d]


M, _ = rig.matrices(preload=True)
tg, omega1, omega2 = 0.15, 2.0, 2.0  # every channel of the rig
# The paper's law's mean loop is unstable above this limit and its free
# decay no longer a linear one; the tracking law has no mean loop
# (docs/sid.md), so with it every mode's damping is asserted.
tracking = 'scheme="tracking"' in open(RIG).read()
limit_hz = math.inf if tracking else 2 * (omega1 + omega2) / tg / (2 * math.pi)
burst_cycles, amp_nm, t0 = 4, 100.0, 0.05
for k in range(6):
    # a wrench burst at the mode's frequency along the mode's own modal
    # force M phi_k (force.block at the centre of mass and torque.block,
    # world axes = the block's at rest): by M-orthogonality it drives mode
    # k alone, the others only through the damping's coupling. Scaled to
    # the modal force of a 100 N m torque along its rotational part.
    G = M @ shapes[:, k]
    g = G[3:] / np.linalg.norm(G[3:])
    W = G * (amp_nm * (shapes[3:, k] @ g)) / (shapes[:, k] @ G)
    T = 1 / f_pre[k]
    n = 40 * burst_cycles
    end = t0 + burst_cycles * T
    lines = ["duration: %.9g" % (end + 6 * T), "dt: 1.0e-4", "inputs:"]
    for a, name in enumerate(["force.block.x", "force.block.y",
                              "force.block.z", "torque.block.x",
                              "torque.block.y", "torque.block.z"]):
        pts = [(0.0, 0.0), (t0, 0.0)] + [
            (t0 + i * T / 40, W[a] * math.sin(2 * math.pi * i / 40))
            for i in range(1, n + 1)]
        lines.append("  %s:" % name)
        lines.append("    points: [" + ", ".join("[%.9g, %.9g]" % p
                                                 for p in pts) + "]")
    yaml = os.path.join(WORK, "burst%d.yaml" % (k + 1))
    with open(yaml, "w") as f:
        f.write("\n".join(lines) + "\n")
    out = os.path.join(WORK, "burst%d" % (k + 1))
    subprocess.run([SIDCAR, "run", RIG, "--scenario", yaml, "--output", out,
                    "--record-every", "5", "--quiet", "--channels",
                    "block.com_*,block.quat_*"], check=True,
                   stdout=subprocess.DEVNULL)
    t, X = response(os.path.join(out, "channels.csv"))
    eta = np.linalg.solve(shapes, X.T).T[:, k]
    sel = t > end + 0.005
    f_sim, zeta_sim = free_decay(t[sel], eta[sel], 4)
    m = res["modes"][k]
    ferr = m["f_damped_hz"] / f_sim - 1
    zerr = m["zeta"] / zeta_sim - 1
    what = ("mode %d: damped %.4f Hz, free response %.4f (%.3f %%); zeta "
            "%.5f, log decrement %.5f (%.1f %%)" %
            (k + 1, m["f_damped_hz"], f_sim, 100 * ferr, m["zeta"], zeta_sim,
             100 * zerr))
    check(abs(ferr) < 5e-3, what + ": frequency within 0.5 %")
    # how much of the other modes the modal filter leaves (their largest
    # modal coordinate against this one's)
    others = np.delete(np.linalg.solve(shapes, X.T).T[sel], k, axis=1)
    purity = np.max(np.abs(others)) / np.max(np.abs(eta[sel]))
    if np.linalg.norm(shapes[:3, k] * np.sqrt(np.diag(M)[:3])) > \
            np.linalg.norm(shapes[3:, k] * np.sqrt(np.diag(M)[3:])):
        # A translation mode, driven mostly by force.block (at the centre
        # of mass, world axes): the burst excites the others only through
        # the damping's coupling (order zeta), a misplaced force by its
        # moment.
        check(purity < 0.1, "mode %d: the modal wrench drives it alone "
              "(others %.3f of it)" % (k + 1, purity))
    # The tracking law is a complex stiffness for a channel moving at one
    # frequency: its damping is asserted where the response is one mode
    # (others under 0.1 of it); with other modes in the same channels it
    # divides by a frequency between theirs (docs/modes.md).
    if tracking and purity >= 0.1:
        j = int(np.argmax(np.max(np.abs(others), axis=0)))
        print("  (mode %d's response carries %.2f of other modes, most of "
              "mode %d: damping not asserted)" % (k + 1, purity,
                                                   j + (j >= k) + 1))
    elif f_pre[k] < limit_hz:
        check(abs(zerr) < 0.1, what + ": damping within 10 %")
    else:
        print("  (mode %d above the mean-loop limit %.2f Hz: damping not "
              "asserted)" % (k + 1, limit_hz))
    # printed: each of the first cycles' decrement against zeta
    print("  mode %d: zeta by cycle %s (%s); the other modes' coordinates "
          "%.3f of this one's" %
          (k + 1, " ".join("%.4f" % z for z in
                           decrement_per_cycle(t[sel], eta[sel], 5)),
           " ".join("%+.1f %%" % (100 * (m["zeta"] / z - 1)) for z in
                    decrement_per_cycle(t[sel], eta[sel], 5)),
           purity))

# -- the powertrain ---------------------------------------------------------
pt = modes(POWERTRAIN, os.path.join(WORK, "powertrain"), "--body", "block")
check(len(pt["modes"]) == 6, "powertrain: six modes (%d)" % len(pt["modes"]))
for m in pt["modes"]:
    check(abs(sum(m["ked"]) - 1) < 1e-9,
          "powertrain mode %d (%.3f Hz): energy shares sum to 1, largest "
          "%.1f %%" % (m["mode"], m["f_undamped_hz"], 100 * max(m["ked"])))
u = Urdf(POWERTRAIN)
group = [n for n in u.links if n not in ("world", "body")]
mass, com, inertia = u.inertia(group)
# the URDF's zero configuration turned as the block stands at rest (the
# mechanism is locked: it turns as one)
Rb = np.array(pt["body_rotation"]).reshape(3, 3)
e = Rb @ u.joint_axis_world("crank")
tra = np.linalg.solve(Rb @ inertia @ Rb.T, e)
d = angle_deg(pt["torque_roll_axis"]["axis"], tra)
check(abs(pt["mass"] - mass) < 1e-6 * mass,
      "powertrain mass %.6g kg (URDF %.6g)" % (pt["mass"], mass))
check(d < 0.1, "powertrain TRA %.4f deg from I^-1 e_crank of its links "
      "(TRA %.4f deg from the crank)" % (d, angle_deg(tra, e)))
import xml.etree.ElementTree as ET  # noqa: E402
eng = ET.parse(POWERTRAIN).getroot().find("{https://sidcar.dev/urdf}engine")
firing = float(eng.get("idle_speed")) / (2 * math.pi) * 4 / 2  # 4 cylinders
check(abs(pt["firing_hz"] - firing) < 1e-9 * firing,
      "firing frequency %.4f Hz (idle %s rad/s, four cylinders, four-stroke)"
      % (pt["firing_hz"], eng.get("idle_speed")))
for m in pt["modes"]:
    check(abs(m["firing_minus_f_hz"] - (firing - m["f_undamped_hz"])) < 1e-6,
          "mode %d: firing - f = %.3f Hz" % (m["mode"], m["firing_minus_f_hz"]))

print("%d failed" % failed)
sys.exit(1 if failed else 0)
