// Rotations the model layer needs beyond sidcar/pose.h (the shared,
// header-only transforms): URDF's roll-pitch-yaw, rotation matrices, the
// principal moments of an inertia. Internal to the model layer.
#ifndef SIDCAR_MODEL_POSE_H
#define SIDCAR_MODEL_POSE_H

#include "sidcar/pose.h"

/// URDF's roll-pitch-yaw [rad] (fixed axes x, then y, then z) as a unit
/// quaternion, the same as urdfdom's Rotation::setFromRPY.
void sc_quat_from_rpy(double roll, double pitch, double yaw, double q[4]);
/// Normalises q in place; the identity if its norm is 0 or not finite.
void sc_quat_normalize(double q[4]);
/// The rotation matrix of q, row-major.
void sc_quat_to_matrix(const double q[4], double r[3][3]);
/// Eigenvalues, ascending, of the symmetric 3x3 given as
/// (xx, xy, xz, yy, yz, zz): an inertia's principal moments.
void sc_sym3_eigenvalues(const double a[6], double ev[3]);

#endif
