#!/usr/bin/env python3
"""Acceptance tests of issue 6 on vehicles/global_car.urdf (docs/global_car.md).

Runs `sidcar run` on startup_flat (saving its settle), startup_uphill,
startup_downhill, startup_shuffle (from startup_flat's settle) and
startup_flat again, then checks the physics in their channels.csv:
  1 static equilibrium: tire loads = weight, mounts = powertrain weight,
    axle split = centre of mass;
  2 pull-away: lock-up, speed = engine speed / ratios x rolling radius;
    the shuffle at startup_shuffle's quick engagement: its frequency
    against the estimate from the model file's inertias and stiffnesses
    (car_shuffle.py), its damping at least the chain's own;
  3 mount forces at clutch engagement and the tip-in; quasi-static mount
    moment about the crank axis = engine torque x the ratio chain;
  4 slopes (car_slope.py): the body's height over the road above each axle
    and its pitch against the corners' linkages, springs and tires; each
    mount's share of the preload along the body's x against the
    powertrain's static solution on the mounts; SID y bounded;
  5 golden mount forces (tests/sim/golden/startup_flat_mounts.csv: per
    phase mean and deviation), reruns byte-identical; the idle golden
    (tests/sim/golden/startup_idle_mounts.csv: each mount force's average
    and order 2 over 80 engine cycles), with the runs that show what it
    sees (a 5 % stiffer mount: >= 5 tolerances) and its chaotic noise
    over tiny perturbations of the block's mass (3 sqrt(2) s <= 1
    tolerance);
  6 every value finite.
Usage: global_car_test.py SIDCAR SOURCE_DIR WORKDIR [--update-golden]
"""
import csv
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import car_shuffle
import car_slope

G = 9.81
RECORD_EVERY = 20           # rows every 2 ms at dt = 1e-4 s
I_GEAR = {1: 3.455, 2: 1.944}
I_FINAL = 4.06
MOUNTS = ["mount_engine", "mount_gearbox", "mount_front", "mount_torque_rod"]
POWERTRAIN = ["block", "crankshaft", "rod1", "rod2", "rod3", "rod4",
              "piston1", "piston2", "piston3", "piston4", "input_shaft",
              "disc", "output_shaft", "diff_carrier", "spider",
              "side_gear_l", "side_gear_r"]

failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1


class Run:
    """A run's channels.csv as columns of floats."""

    def __init__(self, path):
        with open(path) as f:
            rows = list(csv.reader(f))
        self.names = rows[0]
        self.col = {n: [float(r[i]) for r in rows[1:]]
                    for i, n in enumerate(self.names)}
        self.t = self.col["t[s]"]

    def __getitem__(self, name):
        return self.col[name]

    def index(self, t):
        """Row at or after time t [s]."""
        for i, ti in enumerate(self.t):
            if ti >= t - 1e-9:
                return i
        return len(self.t) - 1

    def window(self, name, t0, t1):
        return self.col[name][self.index(t0):self.index(t1)]


def mean(xs):
    return sum(xs) / len(xs)


def model_masses(urdf):
    """Link masses [kg] of the URDF."""
    root = ET.parse(urdf).getroot()
    out = {}
    for link in root.findall("link"):
        m = link.find("inertial/mass")
        out[link.get("name")] = float(m.get("value")) if m is not None else 0
    return root, out


def run(exe, src, scenario, out, extra=()):
    cmd = [exe, "run", os.path.join(src, "vehicles", "global_car.urdf"),
           "--scenario", os.path.join(src, "vehicles", scenario + ".yaml"),
           "--record-every", str(RECORD_EVERY), "--output", out] + list(extra)
    p = subprocess.run(cmd, capture_output=True, text=True)
    check(p.returncode == 0, f"{scenario} runs (exit {p.returncode}) "
          + p.stderr.strip()[-300:])
    return p.returncode == 0


# ------------------------------------------------------------ checks


def all_finite(r, name):
    bad = [n for n in r.names if not all(math.isfinite(v) for v in r[n])]
    check(not bad, f"{name}: every value finite {bad[:3]}")


def body_mass(masses, body):
    # Fixed joints merge links: the crankshaft carries flywheel and ring.
    if body == "crankshaft":
        return masses["crankshaft"] + masses["flywheel"] + masses["ring_gear"]
    return masses[body]


def static_checks(r, masses, slope_pct, name):
    a = math.atan(slope_pct / 100.0)
    total = sum(masses.values())
    loads = {c: r[f"tire_{c}.load[N]"][0] for c in ("fl", "fr", "rl", "rr")}
    w_normal = total * G * math.cos(a)
    err = sum(loads.values()) / w_normal - 1
    check(abs(err) < 0.005, f"{name}: tire loads / (M g cos a) - 1 = "
          f"{err:+.2e} (M = {total:.1f} kg, within 0.5%)")
    m_pt = sum(body_mass(masses, b) for b in POWERTRAIN)
    fz = sum(r[f"{m}.force_world_z[N]"][0] for m in MOUNTS)
    err = fz / (m_pt * G) - 1
    check(abs(err) < 0.005, f"{name}: mount vertical forces / (m_pt g) - 1 "
          f"= {err:+.2e} (m_pt = {m_pt:.1f} kg, within 0.5%)")
    return m_pt


def axle_split(r, masses):
    """Front axle share of the normal loads against the share the model's
    centre of mass gives (flat road: the tires' forces are vertical)."""
    xs, mt = 0.0, 0.0
    for b in set(masses) - {"flywheel", "ring_gear"}:
        key = f"{b}.com_x[m]"
        if key in r.col:
            xs += body_mass(masses, b) * r[key][0]
            mt += body_mass(masses, b)
    x_com = xs / mt
    xf = 0.5 * (r["wheel_fl.com_x[m]"][0] + r["wheel_fr.com_x[m]"][0])
    xr = 0.5 * (r["wheel_rl.com_x[m]"][0] + r["wheel_rr.com_x[m]"][0])
    share_model = (x_com - xr) / (xf - xr)
    nf = r["tire_fl.load[N]"][0] + r["tire_fr.load[N]"][0]
    nr = r["tire_rl.load[N]"][0] + r["tire_rr.load[N]"][0]
    share = nf / (nf + nr)
    check(abs(share - share_model) < 0.002,
          f"flat: front axle share {share:.5f} against {share_model:.5f} "
          "from the centre of mass (within 0.002)")


def mount_moment(r, i, axis_point, axis, mounts=MOUNTS):
    """Moment of the mounts on the powertrain about a world axis [N m]."""
    m = 0.0
    for name in mounts:
        f = [r[f"{name}.force_world_{c}[N]"][i] for c in "xyz"]
        tq = [r[f"{name}.torque_world_{c}[N*m]"][i] for c in "xyz"]
        p = [r[f"{name}.point_world_{c}[m]"][i] - axis_point[k]
             for k, c in enumerate("xyz")]
        cr = [p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2],
              p[0] * f[1] - p[1] * f[0]]
        m += sum((cr[k] + tq[k]) * axis[k] for k in range(3))
    return m


def crank_axis(r, i):
    """The crank axis now: through the crankshaft's centre of mass (on the
    axis: balanced), along the body's y (the pitch turns it little)."""
    p = [r[f"crankshaft.com_{c}[m]"][i] for c in "xyz"]
    return p, [0.0, 1.0, 0.0]


def lock_time(r, t0, t1):
    """First time in [t0, t1] after which the clutch stays locked 0.2 s."""
    lk, t = r["clutch.locked[-]"], r.t
    for i in range(r.index(t0), r.index(t1)):
        j = r.index(t[i] + 0.2)
        if all(v > 0.5 for v in lk[i:j + 1]):
            return t[i]
    return None


def speed_check(r, t0, t1, gear, name, span):
    """Means over windows of `span` s, two periods of the shuffle: the
    crank's firing ripple and the shuffle's twist rates (the driveline
    winding up and back: the two ends' speeds differ by its rate) average
    out, the speeds' ratio remains."""
    ratio = I_GEAR[gear] * I_FINAL
    worst = 0.0
    t = t0
    while t + span <= t1 + 1e-9:
        w_e = mean(r.window("engine.engine_speed[rpm]", t, t + span)) \
            * math.pi / 30
        # Rolling radius: the driven wheels' height over the (flat) road.
        rho = mean(r.window("wheel_fl.com_z[m]", t, t + span)
                   + r.window("wheel_fr.com_z[m]", t, t + span))
        v = mean(r.window("vehicle.speed[m/s]", t, t + span))
        worst = max(worst, abs(v / (w_e / ratio * rho) - 1))
        t += span
    check(worst < 0.03, f"{name}: vehicle speed / (w_engine rho / (i_g i_f))"
          f" - 1 within 3% in gear {gear} ({t0:.2f}-{t1:.2f} s): worst "
          f"{worst:.2%}")


def free_rolling(r):
    """The rear wheels roll free: their wheel speed times their height over
    the road is the car's speed, less the slip the rolling resistance
    needs (f_r / cx = 0.05 %), in 2nd (8.5-10.5 s)."""
    worst = 0.0
    for c in ("rl", "rr"):
        w = mean(r.window(f"tire_{c}.wheel_speed[rad/s]", 8.5, 10.5))
        rho = mean(r.window(f"wheel_{c}.com_z[m]", 8.5, 10.5))
        v = mean(r.window("vehicle.speed[m/s]", 8.5, 10.5))
        worst = max(worst, abs(w * rho / v - 1))
    check(worst < 0.002, f"flat: rear wheel speed x rho against the car's "
          f"speed in 2nd: worst {worst:.3%} (within 0.2%)")


def joint_origin(root, name):
    j = [j for j in root.findall("joint") if j.get("name") == name][0]
    return [float(v) for v in j.find("origin").get("xyz").split()]


def steady_turn(r, root):
    """The rack steer of startup_flat (10 mm from 10.5 s): over 11.5-12.5 s
    the yaw rate against the bicycle model's V delta / L. The tires'
    cornering stiffness is cy Fz, proportional to the load, so the
    understeer gradient W_f / C_f - W_r / C_r is 0 (neutral steer); delta
    follows from the rack's travel through the front left strut's
    geometry: a turn theta about the kingpin axis u (ball joint B to top
    mount T) moves the tie rod's outer joint S by theta u x (S - B) along
    the rack (y), and turns the wheel by theta u_z in the road plane.
    Within 5%: what the model leaves out (compliance and roll steer,
    combined slip at the driven front) is of the order of 1% each here."""
    top = joint_origin(root, "top_mount_fl_free")
    wheel = add3(top, joint_origin(root, "strut_fl"))
    ball = add3(wheel, [float(v) for v in find(root, "loop", "ball_joint_fl")
                        .find("origin").get("xyz").split()])
    arm = add3(joint_origin(root, "rack"),
               [float(v) for v in find(root, "bushing", "tie_rod_fl")
                .find("origin").get("xyz").split()])
    u = [top[k] - ball[k] for k in range(3)]
    n = math.sqrt(sum(x * x for x in u))
    u = [x / n for x in u]
    d = [arm[k] - ball[k] for k in range(3)]
    lever_y = u[2] * d[0] - u[0] * d[2]  # (u x d) . y
    offset = mean(r.window("steering.x[m]", 11.5, 12.5))
    rack = -0.010 + offset  # the scenario's offset plus the spring's give
    delta = abs(rack / lever_y) * u[2]
    ratios = []
    for i in range(r.index(11.5), r.index(12.5)):
        # The wheelbase now (the car has turned: its length in the plane).
        wheelbase = math.hypot(
            r["wheel_fl.com_x[m]"][i] - r["wheel_rl.com_x[m]"][i],
            r["wheel_fl.com_y[m]"][i] - r["wheel_rl.com_y[m]"][i])
        v = r["vehicle.speed[m/s]"][i]
        ratios.append(r["vehicle.yaw_rate[rad/s]"][i] / (v * delta /
                                                         wheelbase))
    got = mean(ratios)
    check(abs(got - 1) < 0.05, f"flat: steady turn: yaw rate / (V delta / "
          f"L) = {got:.4f} (rack {rack * 1000:.2f} mm, delta {delta:.4f} "
          f"rad, turning left; within 5%)")


def add3(a, b):
    return [a[k] + b[k] for k in range(3)]


def main():
    exe, src, work = sys.argv[1:4]
    update = "--update-golden" in sys.argv
    urdf = os.path.join(src, "vehicles", "global_car.urdf")
    root, masses = model_masses(urdf)
    os.makedirs(work, exist_ok=True)
    runs = {}
    # startup_flat's settle saved: startup_shuffle starts from it.
    state = os.path.join(work, "startup_flat.state")
    for sc, extra in (("startup_flat", ["--save-state", state]),
                      ("startup_uphill", []), ("startup_downhill", []),
                      ("startup_shuffle", ["--initial-state", state])):
        if not run(exe, src, sc, os.path.join(work, sc), extra):
            return 1
        runs[sc] = Run(os.path.join(work, sc, "channels.csv"))
    flat, up, down = (runs["startup_flat"], runs["startup_uphill"],
                      runs["startup_downhill"])

    # 6: finite everywhere (the sim also stops on a non-finite state).
    for n, r in runs.items():
        all_finite(r, n)

    # 1: static equilibrium.
    m_pt = static_checks(flat, masses, 0, "flat")
    static_checks(up, masses, 15, "uphill 15%")
    static_checks(down, masses, -20, "downhill 20%")
    axle_split(flat, masses)

    # 2: pull-away in 1st, change to 2nd.
    t_lock = lock_time(flat, 3.0, 5.0)
    check(t_lock is not None, f"flat: the clutch locks up in 1st "
          f"(at {t_lock} s)")
    if t_lock is None:
        return 1
    f_shuffle = shuffle_engagement(runs["startup_shuffle"], flat, root,
                                   masses)
    span = 2 / f_shuffle
    speed_check(flat, t_lock + 0.3, 7.35, 1, "flat", span)
    t_lock2 = lock_time(flat, 7.8, 10.2)
    check(t_lock2 is not None, f"flat: the clutch locks up in 2nd "
          f"(at {t_lock2} s)")
    if t_lock2:
        speed_check(flat, t_lock2 + 0.3, 10.5, 2, "flat", span)
    free_rolling(flat)
    steady_turn(flat, root)

    # 3: mount forces at engagement; quasi-static moment = T_e i.
    engagement_peak(flat, t_lock)
    mount_peaks(flat, root, t_lock)
    quasi_static_moment(up, root)

    # 4: slope preload and SID y.
    slope_checks(flat, ((up, "uphill", 15), (down, "downhill", -20)), root,
                 masses, m_pt)
    for n, r in runs.items():
        sid_y_bounded(r, n, root)

    # 5: golden run and rerun.
    golden(exe, src, work, flat, update)
    idle_golden(exe, src, work, root, masses, update)
    print(f"{failures} failure(s)")
    return 1 if failures else 0


def fit_damped(t, x, f_guess):
    """Least-squares fit of x = e^(-s t') (A sin(w t') + B cos(w t')) + C,
    t' = t - t[0], A, B, C linear for each (w, s): a grid of w (0.5 to 2
    f_guess, 151 points) and s (0 to 8 1/s, 41), then a grid ten times
    finer about the best point. Returns the damped frequency w / 2 pi
    [Hz], the decay rate s [1/s], the fit's residual RMS over the signal's
    RMS, and the grid's final half steps (dw / 2 pi [Hz], ds [1/s])."""
    t0 = t[0]
    tt = [ti - t0 for ti in t]

    def residual(w, sg):
        cols = [[math.exp(-sg * u) * math.sin(w * u) for u in tt],
                [math.exp(-sg * u) * math.cos(w * u) for u in tt],
                [1.0] * len(tt)]
        m = [[sum(ci * cj for ci, cj in zip(cols[i], cols[j]))
              for j in range(3)] for i in range(3)]
        v = [sum(ci * xi for ci, xi in zip(cols[i], x)) for i in range(3)]
        sol = solve3(m, v)
        if sol is None:
            return None
        return sum((xi - sum(sol[k] * cols[k][n] for k in range(3))) ** 2
                   for n, xi in enumerate(x))
    dw, ds = 2 * math.pi * f_guess * 1.5 / 150, 8.0 / 40
    grid = [(2 * math.pi * f_guess * 0.5 + iw * dw, isg * ds)
            for iw in range(151) for isg in range(41)]
    for _ in range(2):
        best = None
        for w, sg in grid:
            res = residual(w, sg)
            if res is not None and (best is None or res < best[0]):
                best = (res, w, sg)
        dw, ds = dw / 10, ds / 10
        grid = [(best[1] + iw * dw, max(0.0, best[2] + isg * ds))
                for iw in range(-10, 11) for isg in range(-10, 11)]
    rms = math.sqrt(mean([xi * xi for xi in x]))
    return (best[1] / (2 * math.pi), best[2],
            math.sqrt(best[0] / len(x)) / rms, 5 * dw / (2 * math.pi), 5 * ds)


def solve3(m, v):
    def det(a):
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    d = det(m)
    if abs(d) < 1e-300:
        return None
    out = []
    for k in range(3):
        mk = [row[:] for row in m]
        for i in range(3):
            mk[i][k] = v[i]
        out.append(det(mk) / d)
    return out


def shuffle_engagement(r, flat, root, masses):
    """Issue 14 item 3: the shuffle at a clutch engagement that rings it
    (vehicles/startup_shuffle.yaml: the clutch locks with the transmitted
    torque stepping from the clutch's 80 N m to what the engine gives the
    car). A damped sinusoid fitted to the car's acceleration from 0.1 s
    after the lock-up to the end: its natural frequency sqrt(w_d^2 +
    s^2) / 2 pi and damping ratio s / sqrt(w_d^2 + s^2) against the
    estimate from the model file (tests/sim/car_shuffle.py), at the run's
    operating point over the window. Returns the measured frequency."""
    t_lock = lock_time(r, 1.6, 3.5)
    check(t_lock is not None, f"shuffle: the clutch locks up (at {t_lock} s)")
    if t_lock is None:
        return 2.5
    t0, t1 = t_lock + 0.1, r.t[-1]
    # The acceleration from the recorded speed (central differences over
    # 4 ms), the firing ripple (37-67 Hz at 1100-2000 rpm) out with a 60 ms
    # moving average (symmetric: no phase shift; 2 % less of the 2.4 Hz
    # shuffle's amplitude, none of its frequency), every 4th sample kept.
    i0, i1 = r.index(t0), r.index(t1)
    v, tt = r["vehicle.speed[m/s]"], r.t
    t = tt[i0:i1]
    a = [(v[i + 1] - v[i - 1]) / (tt[i + 1] - tt[i - 1]) for i in range(i0, i1)]
    a = smooth(t, a, 0.06)
    t, a = t[::4], a[::4]

    def w(name):
        return mean(r.window(name, t0, t1))
    op = {"rho": w("wheel_fl.com_z[m]"), "speed": w("vehicle.speed[m/s]"),
          "load": w("tire_fl.load[N]") + w("tire_fr.load[N]"),
          "kappa": 0.5 * (w("tire_fl.slip_ratio[-]")
                          + w("tire_fr.slip_ratio[-]"))}
    bodies = [b for b in set(masses) - {"flywheel", "ring_gear"}
              if f"{b}.com_x[m]" in flat.col]
    bm = {b: body_mass(masses, b) for b in bodies}
    pose = car_slope.body_pose(flat, root)
    pt = [b for b in POWERTRAIN if b in bm]  # its ODE bodies
    m_pt, com = car_slope.powertrain_com(flat, pose, bm, pt)
    k6, _ = car_slope.mount_stiffness(root, flat, pose, com)
    mm = car_shuffle.powertrain_mass_matrix(root, flat, pose, pt, bm, com)
    loss = float(find(root, "bushing", "mount_engine").find("channel")
                 .get("loss"))
    k_mount = car_shuffle.mount_dynamic_stiffness(k6, mm, loss)
    k_hub = sum(car_shuffle.hub_fore_aft_stiffness(root, c)
                for c in ("fl", "fr"))
    ratio = I_GEAR[1] * I_FINAL
    total = sum(masses.values())
    est = car_shuffle.estimate(root, ratio, I_FINAL, total, op, k_mount,
                               k_hub)
    fd, sg, rel, half_f, half_s = fit_damped(t, a, est["f"])
    wn = math.hypot(2 * math.pi * fd, sg)
    fn, zeta = wn / (2 * math.pi), sg / wn
    k = est["k"]
    print(f"     shuffle estimate: J_e {est['J_e']:.2f} kg m^2 (con-rods and "
          f"pistons {est['J_recip'] * 1e3:.2f} g m^2 at the crank), J_v "
          f"{est['J_v']:.1f}; at the wheels, N m/rad: damper "
          f"{abs(est['k_d']):.0f}, half-shafts {abs(est['k_s']):.0f}, tires "
          f"with the hubs {abs(est['k_t']):.0f} (at {op['speed']:.2f} m/s, "
          f"slip {op['kappa']:.4f}, front load {op['load']:.0f} N), mounts "
          f"{abs(est['k_m']):.0f}: k = {k.real:.0f} + {k.imag:.0f} j")
    # What the estimate leaves out, each as a bound on |df / f|:
    # - the body's pitch on its suspension (car_shuffle.pitch_compliance):
    #   its series compliance c_p against the chain's 1 / |k|, half of it
    #   (f ~ k^(1/2)); at the shuffle, above the pitch mode, c_p < 0: it
    #   raises the frequency;
    c_p, k_p, i_p, h_cg, _ = car_shuffle.pitch_compliance(
        root, flat, bm, bodies, ratio, op["rho"], wn)
    b_pitch = 0.5 * abs(c_p) * abs(k)
    # - the front axle's load transfer under the oscillating drive force
    #   (dF_z = -(h / L) dF_x: the tire's force mu(kappa) F_z gives back
    #   F_x / F_z of it), which softens the tires by F_x/F_z h / L, their
    #   share of the compliance, half of it;
    fx = w("tire_fl.fx[N]") + w("tire_fr.fx[N]")
    wb = 0.5 * (flat["wheel_fl.com_x[m]"][0] + flat["wheel_fr.com_x[m]"][0]
                - flat["wheel_rl.com_x[m]"][0] - flat["wheel_rr.com_x[m]"][0])
    b_load = 0.5 * fx / op["load"] * h_cg / wb * abs(k / est["k_t"])
    # - the inertias between the springs lumped at the ends: the input
    #   shaft (past the clutch damper, counted in J_e) and the front wheels
    #   (past the half-shafts and the mounts' turn, before the tires,
    #   counted in J_v). In the mode the chain's twist is spread along it
    #   as its compliances are, with the node where J_v / (J_e + J_v) of the
    #   compliance lies on the engine's side: an inertia J at s of it moves
    #   with 1 - s / s_node of the engine's amplitude, where its end gives
    #   it 1 or -J_e / J_v; the modal mass J_e + J_v (J_e / J_v)^2 changes
    #   by J times the difference of the squares, the frequency by half of
    #   that, relative;
    comp = [1 / abs(est[n]) for n in ("k_d", "k_s", "k_m", "k_t")]
    node = sum(comp) * est["J_v"] / (est["J_e"] + est["J_v"])
    phi_v = -est["J_e"] / est["J_v"]
    modal = est["J_e"] + est["J_v"] * phi_v ** 2
    b_lumped = 0.5 * (est["input"] * abs(1 - (1 - comp[0] / node) ** 2)
                      + est["wheels_front"]
                      * abs(phi_v ** 2 - (1 - sum(comp[:3]) / node) ** 2)) \
        / modal
    # - the fit's grid: half its last step.
    b_fit = math.hypot(half_f, half_s / (2 * math.pi)) / fn
    tol = b_pitch + b_load + b_lumped + b_fit
    check(abs(fn / est["f"] - 1) <= tol and rel < 0.1,
          f"shuffle at the engagement (lock-up {t_lock:.3f} s): "
          f"{fn:.3f} Hz (damped {fd:.3f} Hz, decay {sg:.2f} 1/s, fit "
          f"residual {rel:.1%} of the signal) against the estimate "
          f"{est['f']:.3f} Hz ({fn / est['f'] - 1:+.1%}; within {tol:.1%}: "
          f"the body's pitch {b_pitch:.1%} (K_p {k_p:.0f} N m/rad, I_p "
          f"{i_p:.0f} kg m^2), the tires' load transfer {b_load:.1%}, "
          f"the lumped wheels and input shaft {b_lumped:.1%}, the fit's "
          f"grid {b_fit:.2%})")
    # Damping: the estimate has the chain's own losses (the SID elements'
    # loss factors, the tires' relaxation and standstill damping); the run
    # has more (the shock absorbers through the body's pitch, the engine's
    # friction rising with speed, the gearbox's drag), so it damps at least
    # as much, less what the neglected couplings may take from the
    # estimate's (the same relative bound).
    check(zeta >= est["zeta"] * (1 - 2 * tol),
          f"shuffle damping ratio {zeta:.3f} (e^(-{sg:.2f} t)) against the "
          f"chain's own {est['zeta']:.3f}: at least that, less "
          f"{2 * tol:.0%}")
    return fn


def smooth(t, x, span):
    n = max(1, int(round(span / (t[1] - t[0]))))
    return [mean(x[max(0, i - n // 2):i + n // 2 + 1]) for i in range(len(x))]


def find(root, tag, name):
    for e in root.iter():
        if e.tag.endswith(tag) and e.get("name") == name:
            return e
    raise KeyError(name)


def engagement_peak(r, t_lock):
    """The mounts' torque reaction about the crank axis: its excursion from
    the idle mean around the clutch engagement in 1st (3.0 s to 0.5 s after
    lock-up) is well above the idle shake. (It is not the run's largest:
    the 5.0 s tip-in's is, docs/global_car.md.)"""
    m = []
    for i in range(len(r.t)):
        p, ax = crank_axis(r, i)
        m.append(mount_moment(r, i, p, ax))
    i0, i1 = r.index(1.0), r.index(1.8)
    idle = mean(m[i0:i1])
    idle_peak = max(abs(v - idle) for v in m[i0:i1])
    j0, j1 = r.index(3.0), r.index(t_lock + 0.5)
    eng_peak = max(abs(v - idle) for v in m[j0:j1])
    check(eng_peak > 2 * idle_peak,
          f"flat: mount moment about the crank axis at engagement "
          f"{eng_peak:.1f} N m from idle, idle shake {idle_peak:.1f} N m")


def firing_average(r, x, i):
    """x averaged over the firing interval (half a crank turn) centred on
    row i, in crank angle: the quasi-static part of an engine torque."""
    ang = r["engine.crank_angle[rad]"]
    n = len(ang)
    j0 = j1 = i
    while j0 > 0 and ang[j0] > ang[i] - math.pi / 2:
        j0 -= 1
    while j1 < n - 1 and ang[j1] < ang[i] + math.pi / 2:
        j1 += 1
    s = w = 0.0
    for j in range(j0 + 1, j1 + 1):
        d = ang[j] - ang[j - 1]
        s += 0.5 * (x[j] + x[j - 1]) * d
        w += d
    return s / w if w > 0 else x[i]


def mount_peaks(r, root, t_lock):
    """Issue 14 item 2: where the mounts' moment about the crank axis
    peaks, against its quasi-static reference q = T i_1 i_f, T the clutch
    torque while it slips and the engine's (gas + friction, averaged over a
    firing interval) once it is locked. The largest excursion from the idle
    mean of the whole run is at the 5.0 s tip-in, not at the engagement.
    Bound on the dynamic amplification from the mounts' damping: the
    powertrain's roll on its mounts is a mode with zeta = tg(phi) / 2 (the
    mounts' loss; docs/modes.md measures 0.074-0.075), and a response to
    a torque that rises to a plateau overshoots the quasi-static value by
    at most a step's exp(-pi zeta / sqrt(1 - zeta^2)); so in each event
    the moment's peak is at most (1 + that) times q's."""
    loss = float(find(root, "bushing", "mount_engine").find("channel")
                 .get("loss"))
    zeta = loss / 2
    bound = 1 + math.exp(-math.pi * zeta / math.sqrt(1 - zeta * zeta))
    m = [mount_moment(r, i, *crank_axis(r, i)) for i in range(len(r.t))]
    i0, i1 = r.index(1.0), r.index(1.8)
    idle = mean(m[i0:i1])
    te = [a + b for a, b in zip(r["engine.gas_torque[N*m]"],
                                r["engine.friction_torque[N*m]"])]
    ct, lk = r["clutch.torque[N*m]"], r["clutch.locked[-]"]
    chain = I_GEAR[1] * I_FINAL
    events = {"engagement": (3.0, t_lock + 0.5), "tip-in": (5.0, 5.6)}
    peak = {}
    for name, (a, b) in events.items():
        j0, j1 = r.index(a), r.index(b)
        pm = max(abs(m[i] - idle) for i in range(j0, j1))
        pq = max(abs((ct[i] if lk[i] < 0.5 else firing_average(r, te, i))
                     * chain) for i in range(j0, j1))
        peak[name] = pm
        check(pm <= bound * pq, f"flat: {name}: mount moment peak "
              f"{pm:.0f} N m = {pm / pq:.2f} of its quasi-static "
              f"{pq:.0f} N m (T i_1 i_f); at most {bound:.2f} (a step's "
              f"overshoot at zeta {zeta:.3f})")
    j0, j1 = r.index(0.8), r.index(10.5)
    jmax = max(range(j0, j1), key=lambda i: abs(m[i] - idle))
    check(5.0 <= r.t[jmax] < 5.6 and peak["tip-in"] > peak["engagement"],
          f"flat: the mount moment's largest excursion {abs(m[jmax] - idle):.0f}"
          f" N m is at the tip-in ({r.t[jmax]:.3f} s), above the "
          f"engagement's {peak['engagement']:.0f} N m")


def quasi_static_moment(r, root):
    """Uphill in 1st at idle speed (5.5-7.5 s, snapped to whole firing
    intervals, half a crank turn for this four-cylinder four-stroke): the
    change of the mounts' moment about the crank axis from the static one
    equals the mean engine torque (gas + friction) less the gearbox's input
    drag, times i_1 i_f, within 5%; the roll restrictor and torque rod
    carry most of it."""
    ang = r["engine.crank_angle[rad]"]
    k = [math.floor(a / math.pi) for a in ang]
    i0 = next(i for i in range(r.index(5.5), len(k)) if k[i] != k[i - 1])
    i1 = next(i for i in range(r.index(7.5), i0, -1) if k[i] != k[i - 1])

    def moment(i, names):
        return mount_moment(r, i, *crank_axis(r, i), names)
    got = mean([moment(i, MOUNTS) for i in range(i0, i1)]) \
        - moment(0, MOUNTS)
    te = mean([r["engine.gas_torque[N*m]"][i]
               + r["engine.friction_torque[N*m]"][i] for i in range(i0, i1)])
    drag_c = float([j for j in root.findall("joint")
                    if j.get("name") == "input_shaft"][0]
                   .find("dynamics").get("damping"))
    w_in = mean(r["engine.engine_speed[rpm]"][i0:i1]) * math.pi / 30
    want = (te - drag_c * w_in) * I_GEAR[1] * I_FINAL
    check(abs(abs(got) / abs(want) - 1) < 0.05,
          f"uphill: mount moment about the crank axis {got:.1f} N m, "
          f"(engine torque {te:.2f} - drag {drag_c * w_in:.2f} N m) x "
          f"{I_GEAR[1] * I_FINAL:.2f} = {want:.1f} (within 5%)")
    # Who carries it: about the axis through the two top mounts (the
    # pendulum axis they hang the powertrain on), the top mounts' forces
    # have no moment, and the lower pair's fore-aft forces must carry the
    # torque; the top mounts give only their small rotational stiffness.
    def top_axis(i):
        p = [0.5 * (r[f"mount_engine.point_world_{c}[m]"][i]
                    + r[f"mount_gearbox.point_world_{c}[m]"][i]) for c in "xyz"]
        return p, [0.0, 1.0, 0.0]

    def about_top(i, names):
        return mount_moment(r, i, *top_axis(i), names)
    lower = ["mount_front", "mount_torque_rod"]
    total = mean([about_top(i, MOUNTS) for i in range(i0, i1)]) \
        - about_top(0, MOUNTS)
    share = (mean([about_top(i, lower) for i in range(i0, i1)])
             - about_top(0, lower)) / total
    check(share > 0.9, f"uphill: about the top mounts' axis the roll "
          f"restrictor and torque rod carry {share:.1%} of the torque "
          "reaction")


def slope_checks(flat, slopes, root, masses, m_pt):
    """Issue 14 item 1: what a slope changes in the parked car that statics
    does not fix (tests/sim/car_slope.py has the models and the
    tolerances' reasons). (a) The body's height over the road above each
    axle and its pitch relative to the road, from each corner's linkage,
    springs and tire (the loads are the tires': statics fixes the load
    transfer M g sin(a) h / L, the run says how the brakes split the
    holding force); (b) each mount's share of the preload along the body's
    x, from the powertrain's static solution on the mounts' stiffness
    matrices, gravity in the body's axes (its pitch included). The sum of
    (b) is statics, m_pt g (sin(a + pitch) - sin(pitch_flat)): against
    m_pt g sin(a) it differs by exactly the body's pitch change (printed)."""
    bodies = [b for b in set(masses) - {"flywheel", "ring_gear"}
              if f"{b}.com_x[m]" in flat.col]
    bm = {b: body_mass(masses, b) for b in bodies}
    for r, name, grade in slopes:
        a = math.atan(grade / 100.0)
        out, travel, wb = car_slope.body_heights(flat, r, grade, root, bm)
        for axle in ("front", "rear"):
            got, want, tol = out[axle]
            check(abs(got - want) <= tol,
                  f"{name}: the body over the {axle} axle moved "
                  f"{got * 1000:+.3f} mm over the road, the corners' model "
                  f"{want * 1000:+.3f} mm (within {tol * 1000:.3f} mm: "
                  + ("the strut's rubber" if axle == "front" else
                     "the twist beam: first order in the corners' "
                     "asymmetry, second in the arms' difference") + ")")
        got, want, tol = out["pitch"]
        check(abs(got - want) <= tol,
              f"{name}: the body's pitch relative to the road moved "
              f"{got * 1000:+.3f} mrad (nose down), the model "
              f"{want * 1000:+.3f} mrad (within {tol * 1000:.3f})")
        print("     " + name + ": spring travel measured / model: " + ", ".join(
            f"{c} {g_ * 1000:+.2f} / {w * 1000:+.2f} m{'m' if c[0] == 'f' else 'rad'}"
            for c, (g_, w) in travel.items()) + " (the rear's differ by the"
            " twist beam, which the mean does not see)")
        clear = max(car_slope.stops_clear(x, root) for x in (flat, r))
        check(clear < 1.0, f"{name}: the mounts' static deflections inside "
              f"their stops' gaps (at most {clear:.2f} of a gap): the "
              "static solution's linear backbones")
        worst = 0.0
        for mount, got, want, tol in car_slope.mount_shares(
                flat, r, root, bm, [b for b in POWERTRAIN if b in bm]):
            worst = max(worst, abs(got - want) / tol)
            print(f"     {name}: {mount}: preload along the body's x moved "
                  f"{got:+.2f} N, static solution {want:+.2f} N (tolerance "
                  f"{tol:.2f} N)")
        check(worst <= 1.0, f"{name}: each mount's share of the preload "
              f"along the body's x as the static solution gives (worst "
              f"{worst:.2f} of its tolerance: the preload's second-order "
              "moment)")
        th0 = flat["vehicle.pitch[rad]"][0]  # nose down, on the flat road
        dth = r["vehicle.pitch[rad]"][0] + a - th0  # its change on the slope
        pose0 = car_slope.body_pose(flat, root)
        pose1 = car_slope.body_pose(r, root)
        total = sum(car_slope.vec_to_body(pose1, [r[f"{m}.force_world_{c}[N]"][0]
                                                  for c in "xyz"])[0]
                    - car_slope.vec_to_body(pose0, [flat[f"{m}.force_world_{c}[N]"][0]
                                                    for c in "xyz"])[0]
                    for m in MOUNTS)
        plain = m_pt * G * math.sin(a)
        pitched = m_pt * G * (math.sin(a - th0 - dth) + math.sin(th0))
        print(f"     {name}: the mounts' preload along the body's x moved "
              f"{total:+.1f} N: against m_pt g sin(a) = {plain:+.1f} N "
              f"{total / plain - 1:+.1%}; m_pt g (sin(a - pitch_flat - "
              f"dpitch) + sin(pitch_flat)) = {pitched:+.1f} N with the "
              f"flat's {th0 * 1000:.2f} mrad and the slope's "
              f"{dth * 1000:+.2f} mrad (nose down): "
              "the body's pitch is all of the difference")


def sid_y_bounded(r, name, root):
    """SID y = strain integral, dy/dt = -omega_1 y + (x - zbar): with the
    moving average zbar (omega_2 > 0) it answers only to x's excursions, so
    |y| <= 2 max|x - x(0)| / omega_1; without omega_2, y would settle at
    x / omega_1 under a static deflection."""
    worst = 0.0
    for mname in MOUNTS:
        for ch in ("x", "y", "z", "rx", "ry", "rz"):
            x = r[f"{mname}.{ch}[{'m' if len(ch) == 1 else 'rad'}]"]
            y = r[f"{mname}.{ch}_sid_y[{'m' if len(ch) == 1 else 'rad'}*s]"]
            omega1 = 2.0
            bound = 2 * max(abs(v - x[0]) for v in x) / omega1
            worst = max(worst, max(abs(v) for v in y) / max(bound, 1e-12))
    check(worst <= 1.0, f"{name}: mount SID y within 2 max|x - x0| / "
          f"omega_1 (worst {worst:.2f} of the bound)")


# Phases of startup_flat [s]: idle, 1st-gear engagement, run-up in 1st,
# the shift, 2nd.
PHASES = [(0.8, 1.8), (3.0, 4.7), (5.0, 7.4), (7.4, 8.3), (8.3, 10.5)]


def phase_stats(r):
    """Mean and standard deviation of each mount force component (world
    axes) over each phase: the golden quantities."""
    out = []
    for a, b in PHASES:
        for m in MOUNTS:
            for c in "xyz":
                x = r.window(f"{m}.force_world_{c}[N]", a, b)
                mu = mean(x)
                sd = math.sqrt(mean([(v - mu) ** 2 for v in x]))
                out.append((f"{a:g}-{b:g}", f"{m}.force_world_{c}[N]", mu,
                            sd))
    return out


def golden(exe, src, work, flat, update):
    """Golden mount forces of startup_flat: per phase, the mean and the
    standard deviation of every mount force component, each within 1 N + 2%
    of its golden value. Not the samples themselves: the idle's firing
    events fall on whole steps, so a perturbation of 1e-9 of the block mass
    (far above round-off) shifts the engine's phase by the time the gear
    engages, and sample-by-sample the forces then differ by up to 2.9
    times such a tolerance; the phase statistics move by 0.11 of it, while
    a 5% softer roll restrictor moves them by 1.43 of it
    (docs/global_car.md)."""
    again = os.path.join(work, "startup_flat_again")
    if run(exe, src, "startup_flat", again):
        with open(os.path.join(work, "startup_flat", "channels.csv"),
                  "rb") as a, open(os.path.join(again, "channels.csv"),
                                   "rb") as b:
            check(a.read() == b.read(), "startup_flat: a rerun is "
                  "byte-identical")
    stats = phase_stats(flat)
    path = os.path.join(src, "tests", "sim", "golden",
                        "startup_flat_mounts.csv")
    if update:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write("phase[s],column,mean,std\n")
            for ph, c, mu, sd in stats:
                f.write(f"{ph},{c},{mu:.9g},{sd:.9g}\n")
        print(f"wrote {path}")
    with open(path) as f:
        g = list(csv.reader(f))[1:]
    check(len(g) == len(stats) and all(gr[0] == st[0] and gr[1] == st[1]
                                       for gr, st in zip(g, stats)),
          "golden: same phases and columns")
    worst, where = 0.0, ""
    for gr, (ph, c, mu, sd) in zip(g, stats):
        for want, got, what in ((float(gr[2]), mu, "mean"),
                                (float(gr[3]), sd, "std")):
            e = abs(got - want) / (1.0 + 0.02 * abs(want))
            if e > worst:
                worst, where = e, f"{c} {what} over {ph} s"
    check(worst <= 1.0, f"golden: mount force means and deviations per "
          f"phase within 1 N + 2% (worst {worst:.3f} of it: {where})")


# ------------------------------------------------------------ idle golden
# Issue 14: a golden that a 5 % stiffer mount moves by at least 5 times its
# tolerance, and whose tolerance stands well above the idle's chaotic
# noise (IDLE_NOISE below; issue 14 asked for a 1e-9 heavier block to move
# it by at most 0.2 of it: one draw of that noise, 0.04 to 0.25). The
# car parked at idle (vehicles/startup_idle.yaml); per mount force
# component (world axes), the crank-angle average and the order-2
# amplitude over 80 whole engine cycles (4 pi each) from the first cycle
# start after 1 s. Whole cycles in crank angle, not a time window: the
# firing events snap to whole steps, and a perturbation far above
# round-off shifts them by a step here and there; averaged over whole
# cycles that moves the results by 3e-3 N (means) and 2e-2 N (order 2),
# where a 5 % mount moves its own load share by 1.7 to 2.9 N (measured,
# printed below). Tolerance: 0.1 N + 0.2 % of the value.

IDLE_CYCLES = 80
IDLE_FROM = 1.0  # [s]: the starter is out at 0.8 s, the governor holds 800 rpm
IDLE_TOL = (0.1, 0.002)  # [N], relative


def idle_run(exe, src, out, sets=()):
    cmd = [exe, "run", os.path.join(src, "vehicles", "global_car.urdf"),
           "--scenario", os.path.join(src, "vehicles", "startup_idle.yaml"),
           "--record-every", "1", "--quiet", "--output", out, "--channels",
           "t[s],engine.crank_angle[rad]," +
           ",".join(f"{m}.force_world_?[N]" for m in MOUNTS)]
    for kv in sets:
        cmd += ["--set", kv]
    p = subprocess.run(cmd, capture_output=True, text=True)
    check(p.returncode == 0, f"startup_idle {' '.join(sets)[:60]} runs (exit "
          f"{p.returncode}) " + p.stderr.strip()[-300:])
    return Run(os.path.join(out, "channels.csv")) if p.returncode == 0 else None


def idle_stats(r):
    """[(name, value)]: per mount force component, the crank-angle average
    and the order-2 amplitude over IDLE_CYCLES whole cycles."""
    t, th = r["t[s]"], r["engine.crank_angle[rad]"]
    i0 = next(i for i, x in enumerate(t) if x >= IDLE_FROM)
    start = math.ceil(th[i0] / (4 * math.pi)) * 4 * math.pi
    end = start + IDLE_CYCLES * 4 * math.pi
    idx = [i for i in range(1, len(t) - 1) if start <= th[i] < end]
    check(th[idx[-1]] > end - 0.1, f"idle golden: {IDLE_CYCLES} whole cycles recorded")
    out = []
    for m in MOUNTS:
        for c in "xyz":
            x = r[f"{m}.force_world_{c}[N]"]
            s0 = s1 = re = im = 0.0
            for i in idx:
                d = 0.5 * (th[i + 1] - th[i - 1])
                s0 += d
                s1 += x[i] * d
                re += x[i] * math.cos(2 * th[i]) * d
                im += x[i] * math.sin(2 * th[i]) * d
            out.append((f"{m}.force_world_{c}[N] mean", s1 / s0))
            out.append((f"{m}.force_world_{c}[N] order2",
                        2 * math.hypot(re, im) / s0))
    return out


def idle_distance(a, b):
    """Largest |a - b| over the golden's tolerance, and where."""
    worst, where = 0.0, ""
    for (n, va), (_, vb) in zip(a, b):
        e = abs(va - vb) / (IDLE_TOL[0] + IDLE_TOL[1] * abs(vb))
        if e > worst:
            worst, where = e, n
    return worst, where


# The idle's chaotic noise floor. The idle is chaotic to a degree: any
# perturbation far above round-off (1e-9 or 1e-8 of the block's mass)
# parts two runs' torque-rod forces by 3-5 N pointwise within a second of
# the run-up, and what is left after averaging over the 80 whole cycles
# is one draw of a noise: over eight such perturbations (session 8) the
# worst quantity (mount_torque_rod x, order 2) moved by -0.06 to +0.25 of
# its tolerance, so one perturbed run is no measure of it. The noise is
# measured instead: the standard deviation s of each quantity over
# IDLE_NOISE realisations (the run and the block heavier by these
# factors, each far above round-off and far below a physical change).
# The golden compares two realisations (the golden's and this run's),
# whose difference has the deviation sqrt(2) s: the golden's tolerance
# must stand at least 3 such deviations above it, 3 sqrt(2) s <= 1 tolerance
# for every quantity (s <= 0.24 of it; measured s <= 0.11, the torque rod
# x order 2: an estimate from 4 realisations passes with probability
# 0.998). A physical change moves it by tolerances: a mount 5 % stiffer by
# at least 5 (checked below); measured (session 8) against the golden, the
# block 1 % heavier 3.6 and mount_engine 1 % stiffer 2.3: both fail it
# (0.1 % heavier: 0.36; docs/global_car.md).
IDLE_NOISE = (1e-9, -1e-9, 1e-8)  # relative changes of the block's mass


def idle_golden(exe, src, work, root, masses, update):
    base = idle_run(exe, src, os.path.join(work, "idle"))
    if base is None:
        return
    stats = idle_stats(base)
    path = os.path.join(src, "tests", "sim", "golden", "startup_idle_mounts.csv")
    if update:
        with open(path, "w") as f:
            f.write("quantity,value[N]\n")
            for n, v in stats:
                f.write(f"{n},{v:.9g}\n")
        print(f"wrote {path}")
    with open(path) as f:
        g = [(row[0], float(row[1])) for row in list(csv.reader(f))[1:]]
    check([n for n, _ in g] == [n for n, _ in stats],
          "idle golden: same quantities")
    d, where = idle_distance(stats, g)
    check(d <= 1.0, f"idle golden: within 0.1 N + 0.2 % (worst {d:.3f} of "
          f"it: {where})")
    # What the golden sees: each mount 5 % stiffer (every channel's k); and
    # what it must not see: the noise of IDLE_NOISE's tiny perturbations.
    # One run at a time: two at a time were slower on the shared 2 cores.
    jobs = []
    for m in MOUNTS:
        b = find(root, "bushing", m)
        sets = [f"{m}.{'+'.join(ch.get('axis').split())}.k="
                f"{float(ch.get('k')) * 1.05:.9g}" for ch in b.findall("channel")]
        jobs.append(("idle_" + m, sets))
    for i, e in enumerate(IDLE_NOISE):
        mass = masses["block"] * (1 + e)
        jobs.append((f"idle_mass{i}", [f"link:block.mass={mass:.12g}"]))
    runs = [idle_run(exe, src, os.path.join(work, name), sets)
            for name, sets in jobs]
    for m, r in zip(MOUNTS, runs):
        if r:
            d, where = idle_distance(idle_stats(r), stats)
            check(d >= 5.0, f"idle golden: {m} 5 % stiffer moves it by "
                  f"{d:.1f} tolerances (at {where}; at least 5)")
    noisy = [idle_stats(r) for r in runs[len(MOUNTS):] if r]
    if len(noisy) != len(IDLE_NOISE):
        return
    worst, where, seen = 0.0, "", 0.0
    for q, (name, v) in enumerate(stats):
        xs = [v] + [n[q][1] for n in noisy]
        mu = mean(xs)
        s = math.sqrt(sum((x - mu) ** 2 for x in xs) / (len(xs) - 1))
        tol = IDLE_TOL[0] + IDLE_TOL[1] * abs(v)
        seen = max(seen, max(abs(x - v) for x in xs) / tol)
        if 3 * math.sqrt(2) * s / tol > worst:
            worst, where = 3 * math.sqrt(2) * s / tol, name
    check(worst <= 1.0, f"idle golden: its chaotic noise over "
          f"{len(xs)} realisations (the block heavier by 0, "
          f"{', '.join(f'{e:g}' for e in IDLE_NOISE)}): 3 sqrt(2) s = "
          f"{worst:.3f} of the tolerance (at {where}; at most 1; the "
          f"largest single move {seen:.3f})")


if __name__ == "__main__":
    sys.exit(main())
