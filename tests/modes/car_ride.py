"""The global car's body bounce and pitch (issue 18), for
modes_global_car.py: `sidcar modes` on the parked car (brakes on, the
shock absorbers' curves zeroed) against the simulator's own free response
after a pitch torque pulse, and against the classic two-DOF bounce/pitch
model computed here from the URDF."""
import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np

from urdf_inertia import Urdf

NS = "{https://sidcar.dev/urdf}"
CORNERS = ("fl", "fr", "rl", "rr")
ZERO_CURVE = "-1:0 0:0 1:0"  # a damper's curve must pass through 0:0


def shocks_zeroed():
    out = []
    for c in CORNERS:
        out += ["--set", "shock_%s.curve=%s" % (c, ZERO_CURVE)]
    return out


def sid_losses_zeroed(path):
    """--set for every SID loss of the model (sid, shaft, bushing channel)."""
    out = []
    for e in ET.parse(path).getroot():
        tag = e.tag.replace(NS, "")
        if tag in ("sid", "shaft") and float(e.get("loss", "0")) != 0.0:
            out += ["--set", "%s:%s.loss=0" % (tag, e.get("name") or e.get("joint"))]
        if tag == "bushing":
            for ch in e:
                if ch.tag == NS + "channel" and float(ch.get("loss", "0")) != 0.0:
                    out += ["--set", "bushing:%s.%s.loss=0" %
                            (e.get("name"), ch.get("axis").replace(" ", "+"))]
    return out


def body_motion(path):
    """t, and the body's centre of mass x, z [m] and pitch [rad] (the
    rotation vector's y of R R0^T, small angles) from a run's channels."""
    with open(path) as f:
        rows = list(csv.reader(f))
    col = {k: i for i, k in enumerate(rows[0])}
    d = np.array([[float(v) for v in r] for r in rows[1:]])
    q = d[:, [col["body.quat_%s[-]" % a] for a in "wxyz"]]
    w0, x0, y0, z0 = q[0]
    # y of q q0^-1 (the world-frame rotation since t = 0), twice: the angle
    dqy = -q[:, 0] * y0 + q[:, 1] * z0 + q[:, 2] * w0 - q[:, 3] * x0
    dqw = q @ q[0]
    return (d[:, col["t[s]"]], d[:, col["body.com_x[m]"]],
            d[:, col["body.com_z[m]"]], 2.0 * dqy * np.sign(dqw))


def fit_poles(t, signals, start):
    """Damped sinusoids with shared poles fitted to every signal (each
    scaled to unit spread) by variable projection: per signal a constant,
    a slow exponential (the SID states' and the patches' creep) and a
    cosine and a sine for each pole; Gauss-Newton with Levenberg damping on
    the poles (sigma [1/s], omega [rad/s]) and the slow rate, from start.
    Returns the poles and the residual's rms (of the unit signals)."""
    ys = [y / np.std(y) for y in signals]

    def residual(p):
        cols = [np.ones_like(t), np.exp(p[-1] * t)]
        for k in range((len(p) - 1) // 2):
            e = np.exp(p[2 * k] * t)
            cols += [e * np.cos(p[2 * k + 1] * t), e * np.sin(p[2 * k + 1] * t)]
        B = np.stack(cols, 1)
        return np.concatenate([y - B @ np.linalg.lstsq(B, y, rcond=None)[0]
                               for y in ys])

    p = np.array(start, float)
    r = residual(p)
    lam = 1e-3
    for _ in range(200):
        J = np.empty((len(r), len(p)))
        for i in range(len(p)):
            dp = np.zeros(len(p))
            dp[i] = 1e-7 * max(1.0, abs(p[i]))
            J[:, i] = (residual(p + dp) - r) / dp[i]
        JtJ, g = J.T @ J, J.T @ r
        step = np.linalg.solve(JtJ + lam * np.diag(np.diag(JtJ)), -g)
        rn = residual(p + step)
        if rn @ rn < r @ r:
            p, r, lam = p + step, rn, lam / 3.0
            if np.max(np.abs(step) / np.maximum(1.0, np.abs(p))) < 1e-10:
                break
        else:
            lam *= 10.0
    poles = [complex(p[2 * k], p[2 * k + 1]) for k in range((len(p) - 1) // 2)]
    return poles, float(np.sqrt(np.mean(r ** 2)))


def two_dof(car):
    """The classic bounce/pitch model: the sprung mass (every link but the
    corners' knuckles, wheels and rear arms, and half of each front lower
    arm) with its pitch inertia, on the front and rear ride rates (the
    wheel rates with the tires' radial rate in series) at the wheel
    centres. Front wheel rate: the spring's k over the square of the
    wheel's vertical travel per unit of strut travel (the McPherson in the
    front view: the knuckle slides along the strut axis and turns about
    the top mount, the ball joint moves on the lower arm's circle about
    its pivot). Rear: the torsion spring over the trailing arm's length
    squared. Returns [(f [Hz], node x from the sprung COM [m])] by
    frequency, and the numbers it used."""
    u = Urdf(car)
    root = ET.parse(car).getroot()
    el = {(e.tag.replace(NS, ""), e.get("name") or e.get("joint")): e
          for e in root if e.tag.startswith(NS)}

    def at(joint):  # a joint's origin, world, zero configuration
        return u.pose[u.joints[joint].find("child").get("link")][0]

    kt = float(el[("tire", "tire_fl")].get("kz"))
    T, W, P = at("top_mount_fl_free"), at("hub_fl"), at("lower_arm_fl_free")
    kp, kR = u.pose["knuckle_fl"]
    ball = el[("loop", "ball_joint_fl")].find("origin").get("xyz")
    B = kp + kR @ np.array([float(v) for v in ball.split()])
    s = u.joint_axis_world("strut_fl")
    rB, rW, aP = B - T, W - T, B - P
    # unit strut travel plus a turn w about x at T: v = s + w x (X - T);
    # the ball joint's (y, z) velocity normal to the arm B - P
    w = -(s[1] * aP[1] + s[2] * aP[2]) / (-rB[2] * aP[1] + rB[1] * aP[2])
    dz_wheel = s[2] + w * rW[1]
    kw_f = float(el[("sid", "spring_fl")].get("k")) / dz_wheel ** 2
    Pr, Wr = at("susp_rl"), at("hub_rl")
    arm = np.hypot(*(Wr - Pr)[[0, 2]])
    kw_r = float(el[("sid", "spring_rl")].get("k")) / arm ** 2

    def ride(k):
        return k * kt / (k + kt)

    unsprung = ["knuckle_%s" % c for c in ("fl", "fr")] + \
        ["wheel_%s" % c for c in CORNERS] + ["arm_rl", "arm_rr"]
    half = ["lower_arm_fl", "lower_arm_fr"]
    m0, c0, I0 = u.inertia([n for n in u.links if n not in unsprung + half])
    mh, ch, _ = u.inertia(half)
    ms = m0 + mh / 2.0
    cs = (m0 * c0 + mh / 2.0 * ch) / ms
    d = (c0 - cs)[[0, 2]]
    Iy = I0[1, 1] + m0 * (d @ d)
    a = np.array([W[0] - cs[0], Wr[0] - cs[0]])
    K = np.array([2.0 * ride(kw_f), 2.0 * ride(kw_r)])
    # a point at x - x_c moves down by theta (x - x_c): z - theta a
    Kq = np.array([[K.sum(), -(K * a).sum()], [-(K * a).sum(), (K * a * a).sum()]])
    lam, vec = np.linalg.eig(np.linalg.solve(np.diag([ms, Iy]), Kq))
    modes = sorted((float(np.sqrt(lam[i].real)) / (2 * np.pi),
                    float(vec[0, i].real / vec[1, i].real)) for i in range(2))
    return modes, {"sprung_kg": ms, "com_x": cs[0], "Iyy": Iy,
                   "wheel_rate_f": kw_f, "wheel_rate_r": kw_r,
                   "ride_f": ride(kw_f), "ride_r": ride(kw_r),
                   "unsprung_kg": u.inertia(unsprung)[0] + mh / 2.0,
                   "car_kg": u.inertia(list(u.links))[0]}


def node_x(m):
    """Where the body's heave vanishes in a mode (from the body's COM, m):
    a point at x - x_c moves z - theta_y (x - x_c)."""
    return m["shape"][2] / m["shape"][4]


def check_car_ride(SIDCAR, SRC, WORK, check):
    car = os.path.join(SRC, "vehicles", "global_car.urdf")
    pulse = os.path.join(SRC, "tests", "modes", "car_pitch_pulse.yaml")
    shocks = shocks_zeroed()
    lossless = sid_losses_zeroed(car)
    out = os.path.join(WORK, "car_ride")
    modes_cmd = [SIDCAR, "modes", car, "--body", "body", "--scenario", pulse,
                 "--lock", ",".join("hub_" + c for c in CORNERS), "--free-ok",
                 "--max-hz", "3.5", "--output", out] + shocks
    runs = {}
    procs = [("modes", subprocess.Popen(modes_cmd, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True))]
    for name, extra in (("free_lossless", lossless), ("free_damped", [])):
        runs[name] = os.path.join(WORK, name)
        cmd = [SIDCAR, "run", car, "--scenario", pulse, "--output",
               runs[name], "--channels", "body.*"] + shocks + extra
        procs.append((name, subprocess.Popen(cmd, stdout=subprocess.PIPE,
                                             stderr=subprocess.PIPE, text=True)))
    for name, p in procs:
        so, se = p.communicate()
        if name == "modes":
            print(so)
        check(p.returncode == 0, "%s exit %d %s" %
              (name, p.returncode, se[-400:] if p.returncode else ""))
    with open(os.path.join(out, "modes.json")) as f:
        res = json.load(f)
    ms = res["modes"]
    # bounce and pitch: the two modes whose body energy is mostly heave and
    # pitch, by frequency; the ride engineer's names: bounce's node lies
    # outside the wheelbase, pitch's inside it
    ride = sorted([m for m in ms if m["ked"][2] + m["ked"][4] > 0.8],
                  key=lambda m: m["f_undamped_hz"])
    check(len(ride) == 2, "two heave-pitch modes under 3.5 Hz (%d)" % len(ride))
    if len(ride) != 2:
        return
    bounce, pitch = ride
    u = Urdf(car)
    body_x = u.inertia(["body"])[1][0]
    axles = sorted(u.pose[u.joints["hub_" + c].find("child").get("link")][0][0]
                   for c in ("fl", "rl"))
    for name, m in (("bounce", bounce), ("pitch", pitch)):
        print("%s: f0 %.4f Hz, fd %.4f Hz, zeta %.4f, node at x %.3f m, "
              "shares x %.1f z %.1f ry %.1f %%" %
              (name, m["f_undamped_hz"], m["f_damped_hz"], m["zeta"],
               body_x + node_x(m), 100 * m["ked"][0], 100 * m["ked"][2],
               100 * m["ked"][4]))
    xb, xp = body_x + node_x(bounce), body_x + node_x(pitch)
    check(not axles[0] < xb < axles[1] and axles[0] < xp < axles[1],
          "bounce's node (x %.3f m) outside the wheelbase %.3f..%.3f m, "
          "pitch's (%.3f m) inside" % (xb, axles[0], axles[1], xp))
    fore_aft = [m for m in ms if m["ked"][0] > 0.6]
    check(len(fore_aft) >= 1, "a fore-aft mode on the tires under 3.5 Hz")
    if not fore_aft:
        return
    fa = fore_aft[0]
    # The free responses, from 0.3 s (the pulse is over at 0.15 s: the
    # first cycles; the wheel hop and mount modes, 9-27 Hz, stay in the
    # residual at a few % of the body's motion) to the end: the poles of
    # bounce, pitch and the fore-aft mode (the body's x takes part in all
    # three), started 3 % off the linearisation's so that the fit finds the
    # data's own optimum.
    for name, key, tol_what in (("free_lossless", "f_undamped_hz", "f0"),
                                ("free_damped", "f_damped_hz", "fd")):
        t, x, z, th = body_motion(os.path.join(runs[name], "channels.csv"))
        sel = t >= 0.3
        tt = t[sel] - t[sel][0]
        start = []
        for m in (bounce, pitch, fa):
            zeta = 0.003 if name == "free_lossless" else m["zeta"]
            om = 2 * np.pi * m[key] * 0.97
            start += [-zeta * om, om]
        poles, rms = fit_poles(tt, [x[sel], z[sel], th[sel]], start + [-1.0])
        print("%s: fit rms %.4f of the unit signals" % (name, rms))
        for label, m, pole in (("bounce", bounce, poles[0]),
                               ("pitch", pitch, poles[1]),
                               ("fore-aft", fa, poles[2])):
            f_free = abs(pole.imag) / (2 * np.pi)
            z_free = -pole.real / abs(pole)
            err = f_free / m[key] - 1.0
            line = ("%s %s: free response %.4f Hz (zeta %.4f) against the "
                    "modes' %s %.4f Hz (zeta %.4f): %+.3f %%" %
                    (name, label, f_free, z_free, tol_what, m[key], m["zeta"],
                     100 * err))
            if label == "fore-aft":
                print("     " + line + " (printed)")
                continue
            # 1 % (issue 18); the lossless response is the undamped
            # linearisation's, the damped one its complex eigenvalue's
            check(abs(err) < 0.01, line)
    # The classic two-DOF model. What it neglects, for bounce: the body's
    # fore-aft motion on the braked tires' patch springs (the modes' share
    # of the kinetic energy in x, s_x: by Rayleigh's quotient, energy the
    # model does not see changes omega^2 by up to that share, f by half),
    # the unsprung masses (wheel hop near 12 Hz: (1.25 / 12)^2 x the
    # unsprung 12 % of the mass, 0.1 %) and the powertrain taken rigid
    # (its heave mode 8 Hz: (1.25 / 8)^2 x 12 % / 2, 0.15 %).
    ((fb2, nb2), (fp2, np2)), numbers = two_dof(car)
    print("two-DOF: sprung %.1f kg (unsprung %.1f of %.1f), COM x %.3f m, "
          "Iyy %.0f kg m^2; wheel rates %.0f / %.0f N/m, ride rates %.0f / "
          "%.0f N/m; bounce %.4f Hz (node %.3f m), pitch %.4f Hz (node %.3f m)"
          % (numbers["sprung_kg"], numbers["unsprung_kg"], numbers["car_kg"],
             numbers["com_x"], numbers["Iyy"], numbers["wheel_rate_f"],
             numbers["wheel_rate_r"], numbers["ride_f"], numbers["ride_r"],
             fb2, nb2, fp2, np2))
    tol = bounce["ked"][0] / 2.0 + 0.001 + 0.0015
    err = fb2 / bounce["f_undamped_hz"] - 1.0
    check(abs(err) < tol, "two-DOF bounce %.4f Hz against the modes' %.4f Hz: "
          "%+.2f %% (tolerance %.2f %%: half the fore-aft energy share %.1f %%"
          " plus the unsprung and powertrain terms)" %
          (fb2, bounce["f_undamped_hz"], 100 * err, 100 * tol,
           100 * bounce["ked"][0]))
    # Pitch: the braked wheels turn with the rear trailing arms, so the
    # tires' longitudinal patch springs (cx Fz / sigma_x) resist the arms'
    # travel: a stiffness the two-DOF model (a car free to roll) does not
    # have. Adding stiffness raises every frequency (Courant-Fischer): the
    # parked car's pitch lies above the two-DOF's.
    check(pitch["f_undamped_hz"] > fp2,
          "parked pitch %.4f Hz above the two-DOF's (rolling) %.4f Hz: %+.1f %%"
          % (pitch["f_undamped_hz"], fp2,
             100 * (pitch["f_undamped_hz"] / fp2 - 1)))
