"""The mount rig's rigid-body eigenproblem computed here, independently of
sidcar: the block's mass and inertia, the mounts' positions, axes and
stiffnesses read from vehicles/mount_rig.urdf with xml.etree; the static
equilibrium and the mounts' preload forces solved linearly; M, K (6x6 at
the centre of mass, world axes) and numpy's eigenvalues."""
import math
import xml.etree.ElementTree as ET

import numpy as np

SC = "{https://sidcar.dev/urdf}"
G = 9.81


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p),
                              math.sin(p), math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def floats(text, n):
    v = [float(t) for t in (text or "").split()]
    return v + [0.0] * (n - len(v))


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def rotation(theta):
    """The rotation matrix of the rotation vector theta."""
    a = np.linalg.norm(theta)
    if a == 0.0:
        return np.eye(3)
    k = skew(theta / a)
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


class MountRig:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        links = {l.get("name"): l for l in root.findall("link")}
        joints = {j.get("name"): j for j in root.findall("joint")}
        block = links["block"]
        inertial = block.find("inertial")
        self.mass = float(inertial.find("mass").get("value"))
        a = inertial.find("inertia").attrib
        ixx, ixy, ixz, iyy, iyz, izz = (float(a[k]) for k in
                                        ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        self.inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        # the frame stands at the world origin (the shaker at 0); the block's
        # link frame at its floating joint's origin, its COM at inertial xyz
        o = joints["block_free"].find("origin")
        self.block_origin = np.array(floats(o.get("xyz"), 3))
        com_local = np.array(floats(inertial.find("origin").get("xyz"), 3))
        self.com = self.block_origin + com_local
        self.mounts = []  # (point, axes R (columns), ktrans[3], krot[3])
        for b in root.findall(SC + "bushing"):
            o = b.find("origin")
            p = np.array(floats(o.get("xyz"), 3))
            R = rpy_matrix(*floats(o.get("rpy"), 3))
            k = [0.0] * 6
            names = ["x", "y", "z", "rx", "ry", "rz"]
            for ch in b.findall("channel"):
                for ax in ch.get("axis").split():
                    k[names.index(ax)] = float(ch.get("k"))
            self.mounts.append((p, R, k[:3], k[3:]))

    def elastic(self, rot):
        """The mounts' stiffness (6x6) on the displacement (dp, dtheta) of
        the COM, world axes, with the block turned by rot (the mount points
        turn with it; the mounts' axes are the rig frame's)."""
        K = np.zeros((6, 6))
        for p, R, kt, kr in self.mounts:
            r = rot @ (p - self.com)
            for c in range(3):
                a = R[:, c]
                J = np.concatenate([a, np.cross(r, a)])
                K += kt[c] * np.outer(J, J)
                J = np.concatenate([np.zeros(3), a])
                K += kr[c] * np.outer(J, J)
        return K

    def static_deflection(self):
        """(dp, dtheta) of the COM under the weight, linear (every mount
        is inside its stops' gaps)."""
        return np.linalg.solve(self.elastic(np.eye(3)),
                               np.array([0, 0, -self.mass * G, 0, 0, 0]))

    def matrices(self, preload):
        """M and K (6x6, COM, world axes). Without preload: the mounts'
        stiffness at the assembled pose. With preload: at the static
        equilibrium (the block turned by its static rotation), plus the
        mounts' static forces turning with the block: the moment r x F of
        a force F of fixed direction (frame 1 is the rig frame's) at r
        from the COM changes by (dtheta x r) x F = [F]x [r]x dtheta, a
        stiffness -[F]x [r]x (the gravity preload term)."""
        M = np.zeros((6, 6))
        M[:3, :3] = self.mass * np.eye(3)
        if not preload:
            M[3:, 3:] = self.inertia
            return M, self.elastic(np.eye(3))
        q0 = self.static_deflection()
        rot = rotation(q0[3:])
        M[3:, 3:] = rot @ self.inertia @ rot.T
        K = self.elastic(rot)
        for p, R, kt, kr in self.mounts:
            r0 = p - self.com
            d = q0[:3] + np.cross(q0[3:], r0)    # the mount point's motion
            F = -R @ (np.array(kt) * (R.T @ d))  # its force on the block
            K[3:, 3:] += -skew(F) @ skew(rot @ r0)
        return M, K

    def modes(self, preload):
        """Undamped frequencies [Hz] ascending and the shapes (columns)."""
        M, K = self.matrices(preload)
        w2, V = np.linalg.eig(np.linalg.solve(M, K))
        order = np.argsort(w2.real)
        return np.sqrt(w2.real[order]) / (2 * math.pi), V[:, order].real

    def torque_roll_axis(self, e):
        t = np.linalg.solve(self.inertia, np.asarray(e, float))
        return t / np.linalg.norm(t)
