"""A URDF's links at the zero configuration and the inertia of a set of
them, computed here from the file with xml.etree (independently of
sidcar's loader): poses composed from the joints' origins, each link's
inertia turned into world axes and moved to the set's centre of mass."""
import math
import xml.etree.ElementTree as ET

import numpy as np


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p),
                              math.sin(p), math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def origin(elem):
    o = elem.find("origin") if elem is not None else None
    xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
    rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
    return np.array(xyz), rpy_matrix(*rpy)


class Urdf:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.links = {l.get("name"): l for l in root.findall("link")}
        self.joints = {j.get("name"): j for j in root.findall("joint")}
        parent_of = {j.find("child").get("link"): j for j in self.joints.values()}
        self.pose = {}

        def pose(name):
            if name not in self.pose:
                j = parent_of.get(name)
                if j is None:
                    self.pose[name] = (np.zeros(3), np.eye(3))
                else:
                    pp, pR = pose(j.find("parent").get("link"))
                    p, R = origin(j)
                    self.pose[name] = (pp + pR @ p, pR @ R)
            return self.pose[name]

        for name in self.links:
            pose(name)

    def joint_axis_world(self, joint):
        j = self.joints[joint]
        a = np.array([float(v) for v in j.find("axis").get("xyz").split()])
        _, R = self.pose[j.find("child").get("link")]
        return R @ a / np.linalg.norm(a)

    def inertia(self, names):
        """Mass, centre of mass and inertia (world axes, about it)."""
        parts = []
        for n in names:
            inertial = self.links[n].find("inertial")
            if inertial is None:
                continue
            m = float(inertial.find("mass").get("value"))
            a = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
            I = np.array([[a["ixx"], a["ixy"], a["ixz"]],
                          [a["ixy"], a["iyy"], a["iyz"]],
                          [a["ixz"], a["iyz"], a["izz"]]])
            lp, lR = self.pose[n]
            p, R = origin(inertial)
            parts.append((m, lp + lR @ p, (lR @ R) @ I @ (lR @ R).T))
        mass = sum(m for m, _, _ in parts)
        com = sum(m * c for m, c, _ in parts) / mass
        total = np.zeros((3, 3))
        for m, c, I in parts:
            d = c - com
            total += I + m * (d @ d * np.eye(3) - np.outer(d, d))
        return mass, com, total
