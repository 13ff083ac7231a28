"""What a slope changes in the parked car that statics does not fix (issue 14
item 1), for tests/sim/global_car_test.py, from the model file and the
static rows (t = 0) of the flat and the slope runs:

  body_heights: the body's height over the road at the front and the rear
    axle, and its pitch, against a model of the car on its four corners:
    the load transfer M g sin(a) h / L (statics), the brakes' split of the
    holding force between the axles (statics leaves it open: read from the
    tires), each corner's spring rate at the wheel and its anti-pitch
    geometry (the tire force's lever in the suspension's kinematics), the
    tires' vertical rate;
  mount_shares: how the change of the powertrain's gravity load along the
    slope (in the body's axes, the body's own pitch included) is shared by
    the four mounts, from the 6 x 6 static solution of the powertrain on
    their stiffness matrices.

Plain Python (no numpy): 3-vectors and small matrices as lists.
"""
import math

G = 9.81
MOUNTS = ["mount_engine", "mount_gearbox", "mount_front", "mount_torque_rod"]


# ------------------------------------------------------------ algebra

def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def mat_vec(m, v):
    return [sum(m[i][k] * v[k] for k in range(len(v))) for i in range(len(m))]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b)))
             for j in range(len(b[0]))] for i in range(len(a))]


def transpose(a):
    return [list(r) for r in zip(*a)]


def skew(v):
    """[v]x: skew(v) w = v x w."""
    return [[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]


def solve(a, b):
    """a x = b by Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [list(a[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(m[i][c]))
        m[c], m[p] = m[p], m[c]
        for i in range(n):
            if i != c:
                f = m[i][c] / m[c][c]
                m[i] = [x - f * y for x, y in zip(m[i], m[c])]
    return [m[i][n] / m[i][i] for i in range(n)]


def quat_matrix(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def rpy_matrix(r, p, y):
    """URDF's rpy: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


# ------------------------------------------------------------ the model file

def find(root, tag, name):
    for e in root.iter():
        if e.tag.endswith(tag) and e.get("name") == name:
            return e
    raise KeyError(name)


def xyz(e):
    return [float(v) for v in e.get("xyz").split()]


def joint(root, name):
    return [j for j in root.findall("joint") if j.get("name") == name][0]


def channel_stiffness(bushing):
    """A bushing's channel stiffnesses [k_x, k_y, k_z], [k_rx, k_ry, k_rz]
    in its own frame."""
    kt, kr = [0.0] * 3, [0.0] * 3
    for ch in bushing.findall("channel"):
        for ax in ch.get("axis").split():
            (kr if ax.startswith("r") else kt)["xyz".index(ax[-1])] = \
                float(ch.get("k"))
    return kt, kr


# ------------------------------------------------------------ the run's rows

def body_pose(r, root, i=0):
    """The body frame in the world at row i: rotation R (body axes in world
    columns) and origin [m] (the body's COM less its inertial origin)."""
    rot = quat_matrix(*[r[f"body.quat_{c}[-]"][i] for c in "wxyz"])
    com = [r[f"body.com_{c}[m]"][i] for c in "xyz"]
    io = xyz(find(root, "link", "body").find("inertial/origin"))
    return rot, sub(com, mat_vec(rot, io))


def to_body(pose, p):
    rot, org = pose
    return mat_vec(transpose(rot), sub(p, org))


def vec_to_body(pose, v):
    return mat_vec(transpose(pose[0]), v)


# ------------------------------------------------------------ (b) mounts

def mount_stiffness(root, flat, pose, com):
    """The powertrain's 6 x 6 stiffness on its mounts about its centre of
    mass, body axes: for each mount its channels' k (its frame's rpy from
    the file) at the point where its force acts (the block's end, recorded:
    the static deflection moves it a few mm from the file's origin, 1 %
    of the levers), K += [[Kt, -Kt [r]x], [[r]x Kt, Kr - [r]x Kt [r]x]]
    (r from the centre of mass); minus the preload's lever term
    sum [F0]x [r]x: a mount's force keeps its direction in the body's axes
    (src/ode/bushing.c: frame 1's axes) while its point turns with the
    block, so the static force F0 (the weight, 1.4 kN on the top mounts
    0.24 m above the centre of mass) gains the moment (dtheta x r) x F0
    (300 N m/rad, 1 to 3 % of the rotations' stiffness)."""
    k = [[0.0] * 6 for _ in range(6)]
    parts = []
    for name in MOUNTS:
        b = find(root, "bushing", name)
        o = b.find("origin")
        rm = rpy_matrix(*[float(v) for v in (o.get("rpy") or "0 0 0").split()])
        kt, kr = channel_stiffness(b)

        def in_body(d):
            return mat_mul(mat_mul(rm, [[d[i] if i == j else 0.0
                                         for j in range(3)]
                                        for i in range(3)]), transpose(rm))
        ktb, krb = in_body(kt), in_body(kr)
        p = to_body(pose, [flat[f"{name}.point_world_{c}[m]"][0] for c in "xyz"])
        f0 = vec_to_body(pose, [flat[f"{name}.force_world_{c}[N]"][0]
                                for c in "xyz"])
        s = skew(sub(p, com))
        blocks = (ktb, [[-x for x in row] for row in mat_mul(ktb, s)],
                  mat_mul(s, ktb),
                  [[a - b_ - g for a, b_, g in zip(ra, rb, rg)]
                   for ra, rb, rg in zip(krb, mat_mul(mat_mul(s, ktb), s),
                                         mat_mul(skew(f0), s))])
        for bi, (oi, oj) in enumerate(((0, 0), (0, 3), (3, 0), (3, 3))):
            for i in range(3):
                for j in range(3):
                    k[oi + i][oj + j] += blocks[bi][i][j]
        parts.append((name, ktb, s, f0))
    return k, parts


def powertrain_com(r, pose, masses, bodies, i=0):
    """Mass [kg] and centre of mass (body frame) of the powertrain's ODE
    bodies at row i."""
    s, m = [0.0] * 3, 0.0
    for b in bodies:
        p = to_body(pose, [r[f"{b}.com_{c}[m]"][i] for c in "xyz"])
        s = [s[k] + masses[b] * p[k] for k in range(3)]
        m += masses[b]
    return m, [x / m for x in s]


def stops_clear(r, root):
    """The largest static deflection of a mount channel with stops over its
    smallest gap (< 1: every backbone is on its linear part)."""
    worst = 0.0
    for name in MOUNTS:
        for ch in find(root, "bushing", name).findall("channel"):
            gaps = [float(st.get("gap")) for st in ch.findall("stop")]
            if not gaps:
                continue
            for ax in ch.get("axis").split():
                unit = "rad" if ax.startswith("r") else "m"
                worst = max(worst, abs(r[f"{name}.{ax}[{unit}]"][0]) / min(gaps))
    return worst


def mount_shares(flat, slope, root, masses, bodies):
    """Per mount: its force's change along the body's x (on the block, N),
    measured and from the static solution, and the tolerance, for the
    slope run against the flat one. The load: the powertrain's weight
    m g in the body's axes, whose change from the flat run (the body's
    pitch on its suspension included) acts at the centre of mass; solved
    K dq = [m dg; 0], each mount's force change -Kt (dx - [r]x dtheta).

    Tolerance, from what the linear solution leaves out: the change of the
    preload term itself (the mounts' forces move by dF, so the moment
    sum (dtheta x r) x dF, second order: |dF| |r| |dtheta| summed) turned
    into mount forces through the same K; the settle's residual (it stops
    with every body slower than 1e-6 m/s under ODE's 10 ms velocity
    damping: m v / tau = 0.015 N on the 150 kg powertrain) below 0.05 N.
    The backbones are linear inside their stops' gaps (stops_clear: the
    caller checks the static deflections are) and the SID damping is 0 at
    the settled state (the settle ends with y = 0), so neither enters."""
    pose0, pose1 = body_pose(flat, root), body_pose(slope, root)
    m, com = powertrain_com(flat, pose0, masses, bodies)
    k, parts = mount_stiffness(root, flat, pose0, com)
    g0 = vec_to_body(pose0, [0.0, 0.0, -G])
    g1 = vec_to_body(pose1, [0.0, 0.0, -G])
    load = [m * (a - b) for a, b in zip(g1, g0)] + [0.0] * 3
    dq = solve(k, load)

    def forces(dq):
        return [[-x for x in mat_vec(kt, sub(dq[:3], mat_vec(s, dq[3:])))]
                for _, kt, s, _ in parts]
    want = forces(dq)
    # Second-order moment bound, through K: unit moments about each axis.
    dth = math.sqrt(dot(dq[3:], dq[3:]))
    lever = [math.sqrt(s[2][1] ** 2 + s[0][2] ** 2 + s[1][0] ** 2)
             for _, _, s, _ in parts]  # |r|, r read back from [r]x
    m2 = sum(math.sqrt(dot(f, f)) * r for f, r in zip(want, lever)) * dth
    tol = [0.05] * len(parts)
    for ax in range(3):
        e = [0.0] * 6
        e[3 + ax] = m2
        fe = forces(solve(k, e))
        tol = [t + abs(f[0]) for t, f in zip(tol, fe)]
    got = []
    for name, *_ in parts:
        f1 = vec_to_body(pose1, [slope[f"{name}.force_world_{c}[N]"][0]
                                 for c in "xyz"])
        f0 = vec_to_body(pose0, [flat[f"{name}.force_world_{c}[N]"][0]
                                 for c in "xyz"])
        got.append(f1[0] - f0[0])
    return [(name, g, w[0], t)
            for (name, *_), g, w, t in zip(parts, got, want, tol)]


# ------------------------------------------------------------ (a) corners
# Each corner is a linkage of one degree of freedom q between the body and
# the braked wheel (the brake locks the wheel to its carrier). The road's
# force F acts at the contact point C = W - rho n (below the wheel centre
# W, rho its height over the road, n the road's normal: not a material
# point, it stays below W) and the carrier's and wheel's weight at W. Its
# generalised force is Q(q) = F . v(C) + m_u g . v(W), v the velocity of
# the carrier's material point per unit q; the springs' is -dV/dq. The
# slope's equilibrium q1 is solved from the flat one's (q0, where the
# settle left them balanced), at finite q1 - q0: the lever of the holding
# force changes by (q1 - q0) |W - P| (the trailing arm turns 0.03-0.07 rad),
# 9 % of the rear's generalised force, too much to linearise.


def rotate(v, w):
    """v turned by the rotation vector w (Rodrigues)."""
    th = math.sqrt(dot(w, w))
    if th == 0.0:
        return list(v)
    k = [x / th for x in w]
    kv = cross(k, v)
    kkv = dot(k, v)
    return [v[i] * math.cos(th) + kv[i] * math.sin(th)
            + k[i] * kkv * (1 - math.cos(th)) for i in range(3)]


class TrailingArm:
    """q: the arm's angle about its hinge (axis a through P), from the
    flat run's static pose; the SID torsion spring k on the hinge."""

    def __init__(self, root, W, c):
        hinge = joint(root, f"susp_{c}")
        self.P, self.a = xyz(hinge.find("origin")), xyz(hinge.find("axis"))
        self.k = float(find(root, "sid", f"spring_{c}").get("k"))
        self.W0 = W

    def pose(self, q):
        """(W, velocity of the carrier's point p per unit q)."""
        W = [a + b for a, b in
             zip(self.P, rotate(sub(self.W0, self.P),
                                [q * x for x in self.a]))]
        return W, lambda p: cross(self.a, sub(p, self.P))

    def elastic(self, q):
        """The springs' generalised force change from q = 0 (N m)."""
        return -self.k * q


class McPherson:
    """q: the lower arm's turn about its pivot axis (its bushing's softest
    rotation). The strut rod turns about its top mount T (a bearing; its
    bending stiffness kept), the knuckle slides on the rod along u and
    turns with it, the ball joint B moves with the arm, the tie rod's
    outer joint S keeps its place along the rack; the coil spring on the
    slide s, with the static force F_s the flat run's spring carries."""

    def __init__(self, root, flat, W, c):
        top = find(root, "bushing", f"top_mount_{c}")
        arm = find(root, "bushing", f"arm_bushing_{c}")
        tie = find(root, "bushing", f"tie_rod_{c}")
        _, kr = channel_stiffness(arm)
        ia = min(range(3), key=lambda i: kr[i])
        ra = rpy_matrix(*[float(v) for v in
                          (arm.find("origin").get("rpy") or "0 0 0").split()])
        self.a_arm, self.k_arm = [ra[i][ia] for i in range(3)], kr[ia]
        self.P_arm = xyz(arm.find("origin"))
        kt_tie, _ = channel_stiffness(tie)
        it = max(range(3), key=lambda i: kt_tie[i])
        self.tie = [1.0 if i == it else 0.0 for i in range(3)]
        _, kr_top = channel_stiffness(top)
        self.k_top = min(kr_top[0], kr_top[1])
        self.T = xyz(top.find("origin"))
        spring = find(root, "sid", f"spring_{c}")
        self.k_s = float(spring.get("k"))
        self.f_s0 = flat[f"spring_{c}.x_spring[N]"][0]
        ball = xyz(find(root, "loop", f"ball_joint_{c}").find("origin"))
        self.start = {"u": xyz(joint(root, f"strut_{c}").find("axis")),
                      "B": [a + b for a, b in zip(W, ball)], "W": W,
                      "S": [a + b for a, b in
                            zip(xyz(joint(root, "rack").find("origin")),
                                xyz(tie.find("origin")))],
                      "s": 0.0, "turn": [0.0, 0.0, 0.0]}
        self.cache = {}

    def rates(self, g):
        """w (the rod's and knuckle's turn) and mu (the slide) per unit q:
        w x (B - T) + mu u = a_arm x (B - P_arm), (w x (S - T) + mu u) . tie
        = 0."""
        dB, dS = sub(g["B"], self.T), sub(g["S"], self.T)
        rhs = cross(self.a_arm, sub(g["B"], self.P_arm))
        rows = [[-skew(dB)[i][j] for j in range(3)] + [g["u"][i]]
                for i in range(3)]
        rows.append([-sum(self.tie[i] * skew(dS)[i][j] for i in range(3))
                     for j in range(3)] + [dot(self.tie, g["u"])])
        sol = solve(rows, rhs + [0.0])
        return sol[:3], sol[3]

    def state(self, q, steps=40):
        """The linkage moved by q: midpoint steps along its motion."""
        key = round(q, 12)
        if key in self.cache:
            return self.cache[key]
        g, h = dict(self.start), q / steps
        for _ in range(steps):
            w, mu = self.rates(g)
            half = self.advance(g, w, mu, h / 2)
            w, mu = self.rates(half)
            g = self.advance(g, w, mu, h)
        self.cache[key] = g
        return g

    def advance(self, g, w, mu, h):
        wh = [x * h for x in w]
        out = dict(g)
        for p in ("B", "S", "W"):
            out[p] = [t + b + mu * h * u for t, b, u in
                      zip(self.T, rotate(sub(g[p], self.T), wh), g["u"])]
        out["u"] = rotate(g["u"], wh)
        out["s"] = g["s"] + mu * h
        out["turn"] = [a + b for a, b in zip(g["turn"], wh)]
        return out

    def pose(self, q):
        g = self.state(q)
        w, mu = self.rates(g)
        return g["W"], lambda p: [a + mu * b for a, b in
                                  zip(cross(w, sub(p, self.T)), g["u"])]

    def elastic(self, q):
        """-(F_s(q) s'(q) - F_s0 s'(0)) - k_arm q - the top mount's bending
        (its turn about the axes across the strut)."""
        g0, g = self.state(0.0), self.state(q)
        _, mu0 = self.rates(g0)
        w, mu = self.rates(g)
        f_s = self.f_s0 + self.k_s * g["s"]
        u = g["u"]
        turn = g["turn"]
        w_perp = sub(w, [dot(w, u) * x for x in u])
        t_perp = sub(turn, [dot(turn, u) * x for x in u])
        return -(f_s * mu - self.f_s0 * mu0) - self.k_arm * q \
            - self.k_top * dot(t_perp, w_perp)


CORNERS = ("fl", "fr", "rl", "rr")


def road_axes(pose, a):
    """The road's normal n, forward l and left t in the body's axes (the
    road rises towards +x by a)."""
    n = vec_to_body(pose, [-math.sin(a), 0.0, math.cos(a)])
    l_ = vec_to_body(pose, [math.cos(a), 0.0, math.sin(a)])
    return n, l_, cross(n, l_)


def corner_travel(corner, flat, slope, pose0, pose1, a, c, m_u, W0, kz):
    """The slope's q1 of one corner, from Q(q1, the slope's loads) -
    Q(0, the flat's) = -(elastic(q1) - elastic(0)) by the secant method,
    and the height change over the road of the body's point above the
    flat run's contact point C0: the road plane is n1 . X = n1 . W1 -
    rho1 in the body's axes (W1 the wheel centre at q1, rho1 = rho0 - dN
    / kz the tire's loaded radius), so the point C0 rises by -n1 . (W1 -
    rho1 n1 - C0)."""
    rho0 = flat[f"wheel_{c}.com_z[m]"][0]
    rho1 = rho0 - (slope[f"tire_{c}.load[N]"][0]
                   - flat[f"tire_{c}.load[N]"][0]) / kz

    def q_ext(q, r, pose, aa, rho):
        W, vel = corner.pose(q)
        n, l_, t = road_axes(pose, aa)
        f = [r[f"tire_{c}.load[N]"][0] * x + r[f"tire_{c}.fx[N]"][0] * y
             + r[f"tire_{c}.fy[N]"][0] * z for x, y, z in zip(n, l_, t)]
        C = [w - rho * x for w, x in zip(W, n)]
        gb = vec_to_body(pose, [0.0, 0.0, -G * m_u])
        return dot(f, vel(C)) + dot(gb, vel(W))
    base = q_ext(0.0, flat, pose0, 0.0, rho0)

    def residual(q):
        return q_ext(q, slope, pose1, a, rho1) - base + corner.elastic(q)
    q_a, q_b = 0.0, 1e-3
    r_a, r_b = residual(q_a), residual(q_b)
    for _ in range(30):
        if r_b == r_a or abs(q_b - q_a) < 1e-12:
            break
        q_a, q_b, r_a = q_b, q_b - r_b * (q_b - q_a) / (r_b - r_a), r_b
        r_b = residual(q_b)
    W1, _ = corner.pose(q_b)
    n0, n1 = road_axes(pose0, 0.0)[0], road_axes(pose1, a)[0]
    C0 = [w - rho0 * x for w, x in zip(W0, n0)]
    C1 = [w - rho1 * x for w, x in zip(W1, n1)]
    # The corner's stiffness about q1 (the springs' and the loads' turning
    # with the carrier), for what a torque from outside the model moves.
    h = 1e-5
    stiffness = -(residual(q_b + h) - residual(q_b - h)) / (2 * h)
    return q_b, -dot(n1, sub(C1, C0)), C0, stiffness


def car_com(r, masses, bodies):
    """Mass [kg] and centre of mass (world) of the listed bodies at row 0."""
    s, m = [0.0] * 3, 0.0
    for b in bodies:
        s = [s[k] + masses[b] * r[f"{b}.com_{c}[m]"][0]
             for k, c in enumerate("xyz")]
        m += masses[b]
    return m, [x / m for x in s]


def body_heights(flat, slope, grade_pct, root, masses):
    """The body's height change over the road above each axle's contact
    points [m] (the mean of the two corners) and its pitch change relative
    to the road [rad] (nose down > 0), the slope run against the flat
    one: {"front": (measured, from the corners, tolerance), "rear": ...,
    "pitch": ...}; per corner the spring's travel (measured, from the
    model); the wheelbase [m].

    The loads are the tires' (statics gives their normal loads, the load
    transfer M g sin(a) h / L, but leaves open how the brakes and the
    tires' standstill springs split the holding force M g sin(a) between
    the axles, and the front wheels' side forces from the steering's give:
    read from the run, as the brake split is)."""
    a = math.atan(grade_pct / 100.0)
    pose0, pose1 = body_pose(flat, root), body_pose(slope, root)
    got, want, travel, stiff = {}, {}, {}, {}
    for c in CORNERS:
        W0 = to_body(pose0, [flat[f"wheel_{c}.com_{x}[m]"][0] for x in "xyz"])
        if c[0] == "f":
            corner, carrier = McPherson(root, flat, W0, c), "knuckle"
        else:
            corner, carrier = TrailingArm(root, W0, c), "arm"
        m_u = masses[f"wheel_{c}"] + masses[f"{carrier}_{c}"]
        kz = float(find(root, "tire", f"tire_{c}").get("kz"))
        q1, dh, C0, stiff[c] = corner_travel(corner, flat, slope, pose0,
                                             pose1, a, c, m_u, W0, kz)
        want[c] = dh
        hts = []
        for r, pose, aa in ((flat, pose0, 0.0), (slope, pose1, a)):
            rot, org = pose
            n_w = [-math.sin(aa), 0.0, math.cos(aa)]
            hts.append(dot(n_w, [o + v for o, v in
                                 zip(org, mat_vec(rot, C0))]))
        got[c] = hts[1] - hts[0]
        unit = "m" if c[0] == "f" else "rad"
        s_got = slope[f"spring_{c}.x[{unit}]"][0] - flat[f"spring_{c}.x[{unit}]"][0]
        s_want = corner.state(q1)["s"] if c[0] == "f" else q1
        travel[c] = (s_got, s_want)
    xs = {c: flat[f"wheel_{c}.com_x[m]"][0] for c in CORNERS}
    wb = 0.5 * (xs["fl"] + xs["fr"] - xs["rl"] - xs["rr"])
    tol = {"front": 0.5 * sum(rubber_give(root, flat, slope, c, travel[c][1])
                              for c in ("fl", "fr")),
           "rear": twist_share(travel, got)
                   + twist_asymmetry(root, travel, got, stiff)}
    out = {}
    for axle, cs in (("front", ("fl", "fr")), ("rear", ("rl", "rr"))):
        out[axle] = (0.5 * (got[cs[0]] + got[cs[1]]),
                     0.5 * (want[cs[0]] + want[cs[1]]), tol[axle])
    out["pitch"] = (slope["vehicle.pitch[rad]"][0] + a
                    - flat["vehicle.pitch[rad]"][0],
                    (out["rear"][1] - out["front"][1]) / wb,
                    (tol["front"] + tol["rear"]) / wb)
    return out, travel, wb


def rubber_give(root, flat, slope, c, ds):
    """What the McPherson corner's rigid linkage leaves out: its rubber.
    The top mount's axial give under the spring force's change k_s ds,
    the arm bushing's under the load's change dN (the arm's ball joint
    holds the knuckle down), and the horizontal give of both under the
    tire's horizontal force change dF_h, which tilts the strut: its
    vertical share sin(the strut's inclination from the vertical) [m]."""
    top = channel_stiffness(find(root, "bushing", f"top_mount_{c}"))[0]
    arm = channel_stiffness(find(root, "bushing", f"arm_bushing_{c}"))[0]
    k_s = float(find(root, "sid", f"spring_{c}").get("k"))
    u = xyz(joint(root, f"strut_{c}").find("axis"))
    incl = math.sqrt(max(0.0, 1 - u[2] * u[2] / dot(u, u)))

    def d(q):
        return slope[f"tire_{c}.{q}[N]"][0] - flat[f"tire_{c}.{q}[N]"][0]
    f_h = math.hypot(d("fx"), d("fy"))
    return (abs(k_s * ds) / top[2] + abs(d("load")) / min(arm)
            + incl * f_h * (1 / min(top[0], top[1]) + 1 / min(arm)))


def twist_share(travel, got):
    """What the rear's mean of two independent arms leaves out: the twist
    beam joins them (equal and opposite torques, so the mean moves only
    at second order in the arms' difference dq about their mean q):
    (dq / q)^2 / 2 of the height change [m]."""
    (a, _), (b, _) = travel["rl"], travel["rr"]
    q, dq = 0.5 * (a + b), 0.5 * (a - b)
    return 0.5 * (dq / q) ** 2 * abs(0.5 * (got["rl"] + got["rr"]))


def twist_asymmetry(root, travel, got, stiff):
    """What the mean of two independent arms leaves out at first order:
    the beam's torques on the arms are equal and opposite, T = k_beam
    (q_rl - q_rr) from the measured travels, but the two corners' stiffness
    K (the spring's and the load's turning with the arm, corner_travel)
    differ with their loads, so the arms give T / K_rl and -T / K_rr, and
    their mean moves by T (1 / K_rl - 1 / K_rr) / 2 [rad], times the
    axle's height change per unit travel [m]. Against the runs' mean
    travel less the independent arms' mean (2026-12-25): downhill 2.7 urad
    for 3.0 predicted, uphill 17 for 21 (the settle of session 8); 35 for
    37 and 67 for 72 (the settle before). With the arms nearly alike
    (downhill now, 0.4 mrad apart) it is all of the difference: the
    second order is 13 times less."""
    k_beam = float(find(root, "shaft", "twist_beam").get("k"))
    (a, _), (b, _) = travel["rl"], travel["rr"]
    q = 0.5 * (a + b)
    torque = k_beam * (a - b)
    shift = 0.5 * torque * (1 / stiff["rl"] - 1 / stiff["rr"])
    return abs(shift / q) * abs(0.5 * (got["rl"] + got["rr"]))
