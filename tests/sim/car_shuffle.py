"""The shuffle estimate (issue 14 item 3) for tests/sim/global_car_test.py:
the driveline's first torsional mode in 1st gear, the engine side against
the car, from the model file's inertias and stiffnesses and the operating
point of the run (speed, tire load and slip). Everything at the wheels.

Inertias: the engine side is the crankshaft with what is bolted to it, the
con-rods and pistons (their kinetic energy averaged over a crank turn, from
the slider-crank's geometry: the same numbers whether the pistons are ODE
bodies or reduced coordinates), the clutch disc and the input shaft, times
i^2; the output shaft times i_f^2, the differential. The car side is the
car's mass at the rolling radius, M rho^2, and the four wheels.

Stiffnesses in series, complex (k (1 + j tg phi) for the SID elements, whose
loop is that of the complex stiffness at any frequency, docs/modes.md): the
clutch damper k_d i^2, the half-shafts through the open differential (equal
torques: 4 k_l k_r / (k_l + k_r)), the two driven tires' longitudinal
springs with the hubs' fore-aft give (the McPherson corners' rubber) at
rho^2, and the powertrain's turn phi on its mounts (it turns the side
gears by phi (1 - 1/i) against the wheels: k_m / (1 - 1/i)^2, k_m its
6 x 6 dynamic stiffness against a pure torque about the crank axis). A
rolling tire's spring k_t = C_kappa / sigma_x (C_kappa the Magic Formula's
slope at the operating slip) with its standstill damper c_x in parallel,
in series with the relaxation's damper C_kappa / V (docs/tire.md):
Z_t = (k_t + j w c_x) j w tau / (1 + j w tau), tau = sigma_x / V.
The mode: w_c = sqrt(k*(w) / J_red), J_red = J_e J_v / (J_e + J_v), by
fixed point in w = |w_c|: natural frequency |w_c| / 2 pi, damping ratio
Im(w_c) / |w_c|.
"""
import cmath
import math

import car_slope as cs


def find(root, tag, name):
    for e in root.iter():
        if e.tag.endswith(tag) and e.get("name") == name:
            return e
    raise KeyError(name)


def link(root, name):
    return [l for l in root.findall("link") if l.get("name") == name][0]


def joint(root, name):
    return [j for j in root.findall("joint") if j.get("name") == name][0]


def iyy(root, name):
    return float(link(root, name).find("inertial/inertia").get("iyy"))


def mass(root, name):
    return float(link(root, name).find("inertial/mass").get("value"))


def xyz(e, attr="xyz"):
    return [float(v) for v in (e.get(attr) or "0 0 0").split()]


def rigid_with(root, name):
    """The link and every link joined to it by fixed joints."""
    out, todo = [], [name]
    while todo:
        n = todo.pop()
        out.append(n)
        todo += [j.find("child").get("link") for j in root.findall("joint")
                 if j.get("type") == "fixed"
                 and j.find("parent").get("link") == n]
    return out


def reciprocating_inertia(root):
    """The con-rods' and pistons' inertia reduced to the crank, averaged
    over a turn [kg m^2]: with the crank radius r = stroke / 2 and the rod
    l = conrod of the sidcar:engine element, the piston pin at
    s(theta) = r cos(theta) + sqrt(l^2 - r^2 sin^2(theta)) along the bore,
    the rod's centre of mass at a from the big end (its link's inertial
    origin along the rod, the pin being the sidcar:loop's origin), the
    rod's angle phi = asin(r sin(theta) / l):
      J(theta) = m_p s'^2 + m_rod |G'|^2 + I_rod phi'^2   (' = d/dtheta),
    whose mean over a turn is m_big r^2 + (m_small + m_p) r^2 (1/2 +
    lambda^2 / 8 + ...) + (I_rod - m_rod a b) r^2 / (2 l^2), with m_big =
    m_rod b / l, m_small = m_rod a / l, b = l - a (the classical two-mass
    split with its correction), summed over the cylinders."""
    eng = [e for e in root.iter() if e.tag.endswith("engine")][0]
    r, l = float(eng.get("stroke")) / 2, float(eng.get("conrod"))
    loops = [e for e in root.iter() if e.tag.endswith("loop")]
    crank = joint(root, eng.get("crank")).find("child").get("link")
    # The rods: on the crank's pins, in the file's order (paired with the
    # pistons by their piston-pin loops where the file has them).
    pins = [j.find("child").get("link") for j in root.findall("joint")
            if j.get("type") in ("continuous", "revolute")
            and j.find("parent").get("link") == crank]
    total = 0.0
    for n_cyl, bore in enumerate(eng.get("pistons").split()):
        piston = joint(root, bore).find("child").get("link")
        loop = [e for e in loops if e.get("link2") == piston]
        rod = loop[0].get("link1") if loop else pins[n_cyl]
        com = xyz(link(root, rod).find("inertial/origin"))
        # the centre of mass's distance from the big end along the rod
        # (towards the piston pin, the loop's origin in the rod's frame)
        pin = xyz(loop[0].find("origin")) if loop else com
        a = sum(p * c for p, c in zip(pin, com)) / math.sqrt(
            sum(p * p for p in pin))
        m_rod, m_p, i_rod = mass(root, rod), mass(root, piston), iyy(root, rod)
        n = 720
        acc = 0.0
        for k in range(n):
            th, h = 2 * math.pi * k / n, 1e-6

            def pose(t):
                # crank pin A, pin B along the bore (z), the rod's angle
                ax, az = r * math.sin(t), r * math.cos(t)
                bz = az + math.sqrt(l * l - ax * ax)
                return ax, az, bz, math.asin(ax / l)
            p1, p0 = pose(th + h), pose(th - h)
            d = [(x1 - x0) / (2 * h) for x1, x0 in zip(p1, p0)]
            gx = (1 - a / l) * d[0]
            gz = (1 - a / l) * d[1] + (a / l) * d[2]
            acc += m_p * d[2] ** 2 + m_rod * (gx * gx + gz * gz) \
                + i_rod * d[3] ** 2
        total += acc / n
    return total


def mf_slope(tire, kappa):
    """dF_x/dkappa / F_z of the tire law at the slip kappa: the simplified
    Magic Formula D sin(C atan(B kappa)), D = mu F_z, B C D = cx F_z,
    E = curv_x (0 by default); C = shape_x, its default 1.65 (tire_law.h)
    where the file leaves it out."""
    mu, cx = float(tire.get("mu")), float(tire.get("cx"))
    c = float(tire.get("shape_x") or 1.65)
    e = float(tire.get("curv_x") or 0.0)
    b = cx / (c * mu)
    h = 1e-6

    def f(k):
        bk = b * k
        return mu * math.sin(c * math.atan(bk - e * (bk - math.atan(bk))))
    return (f(kappa + h) - f(kappa - h)) / (2 * h)


def estimate(root, ratio, i_final, total_mass, op, k_mount, k_hub,
             extra=None):
    """The shuffle's natural frequency [Hz], damping ratio and the parts.
    op: the operating point {"rho": rolling radius [m], "speed": [m/s],
    "load": front axle load [N], "kappa": the front tires' mean slip}.
    k_mount(w): the powertrain's dynamic stiffness on its mounts against a
    torque about the crank axis [N m/rad, complex]; k_hub: the driven
    wheels' hubs' fore-aft stiffness, both [N/m], in series with their
    tires. extra: inertias [kg m^2 at the wheels] moved between the sides
    ({"J_e": dJ, "J_v": dJ}) for the tolerance's bounds."""
    crank = joint(root, [e for e in root.iter() if e.tag.endswith("engine")][0]
                  .get("crank")).find("child").get("link")
    clutch = [e for e in root.iter() if e.tag.endswith("clutch")][0]
    hub = joint(root, clutch.get("joint2"))
    disc, input_shaft = hub.find("child").get("link"), \
        hub.find("parent").get("link")
    j_crank = sum(iyy(root, n) for n in rigid_with(root, crank))
    j_recip = reciprocating_inertia(root)
    j_e = (j_crank + j_recip + iyy(root, disc) + iyy(root, input_shaft)) \
        * ratio ** 2 + iyy(root, "output_shaft") * i_final ** 2 \
        + iyy(root, "diff_carrier") + iyy(root, "spider") \
        + iyy(root, "side_gear_l") + iyy(root, "side_gear_r")
    rho = op["rho"]
    wheels = sum(iyy(root, f"wheel_{c}") for c in ("fl", "fr", "rl", "rr"))
    j_v = total_mass * rho ** 2 + wheels
    if extra:
        j_e += extra.get("J_e", 0.0)
        j_v += extra.get("J_v", 0.0)
    j_red = j_e * j_v / (j_e + j_v)
    damper = [e for e in root.iter() if e.tag.endswith("sid")
              and e.get("joint") == clutch.get("joint2")][0]
    k_d = float(damper.get("k")) * (1 + 1j * float(damper.get("loss"))) \
        * ratio ** 2
    sl, sr = find(root, "shaft", "halfshaft_l"), find(root, "shaft",
                                                      "halfshaft_r")
    kl = float(sl.get("k")) * (1 + 1j * float(sl.get("loss")))
    kr = float(sr.get("k")) * (1 + 1j * float(sr.get("loss")))
    k_s = 4 * kl * kr / (kl + kr)
    tire = find(root, "tire", "tire_fl")
    sigma, c_x = float(tire.get("sigma_x")), float(tire.get("damping_x") or 0)
    k_t = mf_slope(tire, op["kappa"]) * op["load"] / sigma  # both tires
    tau = sigma / op["speed"]
    w = math.sqrt(1 / (1 / k_d.real + 1 / k_s.real) / j_red)
    for _ in range(100):
        z_t = 1 / (1 / ((k_t + 1j * w * 2 * c_x) * (1j * w * tau)
                        / (1 + 1j * w * tau)) + 1 / k_hub) * rho ** 2
        k_m = k_mount(w) / (1 - 1 / ratio) ** 2
        k = 1 / (1 / k_d + 1 / k_s + 1 / z_t + 1 / k_m)
        wc = cmath.sqrt(k / j_red)
        if abs(abs(wc) - w) < 1e-12 * w:
            break
        w = abs(wc)
    return {"f": abs(wc) / (2 * math.pi), "zeta": wc.imag / abs(wc),
            "J_e": j_e, "J_v": j_v, "J_recip": j_recip, "J_red": j_red,
            "k": k, "k_d": k_d, "k_s": k_s, "k_t": z_t, "k_m": k_m,
            "wheels_front": iyy(root, "wheel_fl") + iyy(root, "wheel_fr"),
            "input": iyy(root, input_shaft) * ratio ** 2}


def hub_fore_aft_stiffness(root, c):
    """The McPherson corner's stiffness against a fore-aft force at the
    wheel centre W [N/m] (a driven wheel: the tire's force reaches the
    knuckle at the hub, its moment goes to the half-shaft), from the
    corner's rubber: the strut (rod and knuckle, rigid: the coil spring
    carries no fore-aft load) on its top mount's six channels, the lower
    arm on its bushing's six (its yaw, 3e4 N m/rad over the 0.32 m arm, is
    the softest path: 0.29 MN/m at the ball joint), the ball joint between
    them, the tie rod along the rack. Two rigid bodies, 12 degrees of
    freedom, the ball joint a stiff penalty spring (1e11 N/m, 1e-5 of the
    compliance)."""
    top = find(root, "bushing", f"top_mount_{c}")
    arm = find(root, "bushing", f"arm_bushing_{c}")
    tie = find(root, "bushing", f"tie_rod_{c}")
    T = xyz(top.find("origin"))
    W = [a + b for a, b in zip(T, xyz(joint(root, f"strut_{c}")
                                      .find("origin")))]
    B = [a + b for a, b in zip(W, xyz(find(root, "loop", f"ball_joint_{c}")
                                      .find("origin")))]
    S = [a + b for a, b in zip(xyz(joint(root, "rack").find("origin")),
                               xyz(tie.find("origin")))]
    P = xyz(arm.find("origin"))
    refs = [W, B]  # body 0 the strut about W, body 1 the arm about B
    K = [[0.0] * 12 for _ in range(12)]

    def frame(b):
        return cs.rpy_matrix(*xyz(b.find("origin"), "rpy"))

    def spring(bushing_or_k, p, bodies):
        if isinstance(bushing_or_k, tuple):
            kt, kr, rm = bushing_or_k
        else:
            kt, kr = cs.channel_stiffness(bushing_or_k)
            rm = frame(bushing_or_k)
        d = [[kt[i] if i == j else 0.0 for j in range(3)] for i in range(3)]
        e = [[kr[i] if i == j else 0.0 for j in range(3)] for i in range(3)]
        kt_b = cs.mat_mul(cs.mat_mul(rm, d), cs.transpose(rm))
        kr_b = cs.mat_mul(cs.mat_mul(rm, e), cs.transpose(rm))
        # relative motion at p: rows 0-2 translation, 3-5 rotation
        Bm = [[0.0] * 12 for _ in range(6)]
        for body, sign in bodies:
            s = cs.skew(cs.sub(p, refs[body]))
            for i in range(3):
                Bm[i][6 * body + i] += sign
                Bm[3 + i][6 * body + 3 + i] += sign
                for j in range(3):
                    Bm[i][6 * body + 3 + j] -= sign * s[i][j]
        kloc = [[0.0] * 6 for _ in range(6)]
        for i in range(3):
            for j in range(3):
                kloc[i][j] = kt_b[i][j]
                kloc[3 + i][3 + j] = kr_b[i][j]
        kb = cs.mat_mul(cs.mat_mul(cs.transpose(Bm), kloc), Bm)
        for i in range(12):
            for j in range(12):
                K[i][j] += kb[i][j]
    eye = [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    spring(top, T, [(0, 1)])
    spring(arm, P, [(1, 1)])
    spring(tie, S, [(0, 1)])
    spring(([1e11] * 3, [0.0] * 3, eye), B, [(0, 1), (1, -1)])
    f = [1.0] + [0.0] * 11  # 1 N along x at W, body 0's reference
    q = cs.solve(K, f)
    return 1.0 / q[0]


def powertrain_mass_matrix(root, r, pose, bodies, masses, com):
    """The powertrain's 6 x 6 mass matrix about its centre of mass (body
    axes, the links' inertia tensors as the file gives them, their frames
    the body's at the settled pose: the crank's turn at rest is 0), each
    link at its recorded centre of mass (the crankshaft's fixed links at
    their joints' offsets from it). The parts that turn about the crank's
    axis in the housing (crankshaft, shafts, differential: everything but
    the block) keep their mass but not their own iyy: the driveline's
    coordinates carry their spin (J_e), the housing's turn leaves them
    where they are."""
    m_tot = sum(masses[b] for b in bodies)
    inertia = [[0.0] * 3 for _ in range(3)]
    parts = []
    for b in bodies:
        base = cs.to_body(pose, [r[f"{b}.com_{c}[m]"][0] for c in "xyz"])
        names = rigid_with(root, b)
        if len(names) == 1:
            parts.append((b, base))
            continue
        # merged body: its links at their offsets from the root link's
        # origin, the recorded COM being the merged one
        offs, pos = {b: [0.0] * 3}, {}
        for n in names[1:]:
            j = [j for j in root.findall("joint")
                 if j.get("type") == "fixed" and j.find("child").get("link") == n][0]
            offs[n] = [a + d for a, d in zip(offs[j.find("parent").get("link")],
                                             xyz(j.find("origin")))]
        ms = sum(mass(root, n) for n in names)
        mc = [sum(mass(root, n) * offs[n][k] for n in names) / ms
              for k in range(3)]
        for n in names:
            parts.append((n, [base[k] + offs[n][k] - mc[k] for k in range(3)]))
    housing = joint(root, [e for e in root.iter() if e.tag.endswith("engine")][0]
                    .get("crank")).find("parent").get("link")
    for n, p in parts:
        e = link(root, n).find("inertial/inertia")
        if n != housing:
            e = dict(e.attrib, iyy="0")
        t = [[float(e.get("ixx")), float(e.get("ixy")), float(e.get("ixz"))],
             [float(e.get("ixy")), float(e.get("iyy")), float(e.get("iyz"))],
             [float(e.get("ixz")), float(e.get("iyz")), float(e.get("izz"))]]
        d = [p[k] - com[k] for k in range(3)]
        dd = sum(x * x for x in d)
        m = mass(root, n)
        for i in range(3):
            for j in range(3):
                inertia[i][j] += t[i][j] + m * ((dd if i == j else 0.0)
                                                - d[i] * d[j])
    mm = [[0.0] * 6 for _ in range(6)]
    for i in range(3):
        mm[i][i] = m_tot
        for j in range(3):
            mm[3 + i][3 + j] = inertia[i][j]
    return mm


def mount_dynamic_stiffness(k6, mm, loss):
    """w -> the powertrain's dynamic stiffness against a pure torque about
    the crank axis (y): 1 / ((K (1 + j tg) - w^2 M)^-1)_yy: its rotation
    under the torque with every coupled translation and rotation free (the
    mounts' elastic centre is off the crank axis) and its inertia."""

    def k_of(w):
        a = [[k6[i][j] * (1 + 1j * loss) - w * w * mm[i][j] for j in range(6)]
             for i in range(6)]
        return 1 / cs.solve(a, [0, 0, 0, 0, 1, 0])[4]
    return k_of


UNSPRUNG = ("wheel_", "knuckle_", "arm_r", "strut_rod_", "lower_arm_")


def pitch_compliance(root, flat, masses, bodies, ratio, rho, w):
    """What the estimate leaves out, as a compliance in series at the
    wheels [rad/(N m), signed]: the body's pitch on its suspension. The
    tire force F = T / rho at the road, h below the car's centre of mass,
    pitches the sprung body by theta = -F h / (K_p - I_p w^2); the housing
    turns with the body (so the side gears by theta (1 - 1/i) against the
    engine's inertia, as on the mounts) and the hubs, h - rho below the
    centre of mass, move fore-aft by (h - rho) theta: the chain gives
    c_p = (h / rho) (1 - 1/i + (h - rho) / rho) / (K_p - I_p w^2).
    K_p: the axles' rates (each corner's spring at the wheel, from its
    linkage, in series with its tire) times their distance from the centre
    of mass squared; I_p: the sprung bodies' pitch inertia about it."""
    pose = cs.body_pose(flat, root)
    m, com = cs.car_com(flat, masses, bodies)
    k_p = 0.0
    for c in ("fl", "fr", "rl", "rr"):
        W0 = cs.to_body(pose, [flat[f"wheel_{c}.com_{x}[m]"][0] for x in "xyz"])
        corner = cs.McPherson(root, flat, W0, c) if c[0] == "f" \
            else cs.TrailingArm(root, W0, c)
        h = 1e-5
        k_q = -(corner.elastic(h) - corner.elastic(-h)) / (2 * h)
        _, vel = corner.pose(0.0)
        C = [W0[0], W0[1], W0[2] - flat[f"wheel_{c}.com_z[m]"][0]]
        k_w = k_q / vel(C)[2] ** 2
        kz = float(find(root, "tire", f"tire_{c}").get("kz"))
        k_p += 1 / (1 / k_w + 1 / kz) * (flat[f"wheel_{c}.com_x[m]"][0]
                                         - com[0]) ** 2
    i_p = 0.0
    for b in bodies:
        if b.startswith(UNSPRUNG):
            continue
        own = sum(iyy(root, n) for n in rigid_with(root, b))
        dx = flat[f"{b}.com_x[m]"][0] - com[0]
        dz = flat[f"{b}.com_z[m]"][0] - com[2]
        i_p += own + masses[b] * (dx * dx + dz * dz)
    h_cg = com[2]
    c_p = (h_cg / rho) * (1 - 1 / ratio + (h_cg - rho) / rho) \
        / (k_p - i_p * w * w)
    return c_p, k_p, i_p, h_cg, com[0]
