// Joints finished, links merged into bodies through fixed joints (as
// MuJoCo does), and the diagnostics for what a run cannot simulate.
//
// A body's mass is the sum of its links'; its centre of mass the
// mass-weighted mean of theirs; its inertia about that centre the sum of
// each link's inertia turned into the body's axes, R I R^T, plus the
// parallel-axis term m (|d|^2 E - d d^T), d = link COM - body COM.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "loader.h"
#include "inertia.h"
#include "sidcar/pose.h"

static void finish_joints(scModel *m) {
  for (int j = 0; j < m->njoint; ++j) {
    scJoint *J = &m->joint[j];
    double *a = J->axis;
    double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (J->type == SC_JOINT_FIXED || J->type == SC_JOINT_FLOATING ||
        !(n > 0.0) || !isfinite(n)) {
      // no axis, or <axis/> without xyz: URDF's default
      a[0] = 1.0;
      a[1] = a[2] = 0.0;
    } else {
      for (int i = 0; i < 3; ++i) a[i] /= n;
    }
    if (J->type != SC_JOINT_REVOLUTE && J->type != SC_JOINT_PRISMATIC)
      J->has_limits = false;
  }
}

// The link's inertia about the body's COM, in the body's axes: I[3][3] +=.
static void add_link_inertia(const scLink *L, const double com[3],
                             double I[3][3]) {
  double q[4];
  sc_quat_mul(L->in_body.q, L->inertial.q, q);
  double R[9];
  sc_quat_to_matrix(q, R);
  const double *a = L->inertia;
  double Il[3][3] = {{a[0], a[1], a[2]}, {a[1], a[3], a[4]},
                     {a[2], a[4], a[5]}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) s += R[3 * r + k] * Il[k][l] * R[3 * c + l];
      I[r][c] += s;
    }
  double c[3];
  sc_quat_rotate(L->in_body.q, L->inertial.p, c);
  double d[3];
  for (int i = 0; i < 3; ++i) d[i] = c[i] + L->in_body.p[i] - com[i];
  double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      I[r][k] += L->mass * ((r == k ? d2 : 0.0) - d[r] * d[k]);
}

static bool merge(scLoader *ld) {
  scModel *m = ld->m;
  m->body = calloc((size_t)m->nlink, sizeof *m->body);
  if (!m->body) return sc_ld_oom(ld);
  // link i's parent comes before it: one pass
  for (int i = 0; i < m->nlink; ++i) {
    scLink *L = &m->link[i];
    const scJoint *J = i > 0 ? &m->joint[L->parent_joint] : NULL;
    if (J && J->type == SC_JOINT_FIXED) {
      const scLink *P = &m->link[J->parent];
      L->body = P->body;
      L->in_body = sc_pose_mul(&P->in_body, &J->origin);
      continue;
    }
    scBody *b = &m->body[m->nbody];
    L->body = m->nbody++;
    L->in_body = sc_pose_identity();
    b->root_link = i;
    b->parent_joint = J ? L->parent_joint : -1;
    b->is_world = i == 0 && strcmp(L->name, "world") == 0;
  }
  // mass and centre of mass, then the inertia about it (one pass each)
  double *I = calloc((size_t)m->nbody * 9, sizeof *I);
  if (!I) return sc_ld_oom(ld);
  for (int i = 0; i < m->nlink; ++i) {
    const scLink *L = &m->link[i];
    scBody *b = &m->body[L->body];
    double c[3];
    sc_quat_rotate(L->in_body.q, L->inertial.p, c);
    b->mass += L->mass;
    for (int k = 0; k < 3; ++k) b->com[k] += L->mass * (c[k] + L->in_body.p[k]);
  }
  for (int bi = 0; bi < m->nbody; ++bi)
    for (int k = 0; k < 3; ++k)
      m->body[bi].com[k] =
          m->body[bi].mass > 0.0 ? m->body[bi].com[k] / m->body[bi].mass : 0.0;
  for (int i = 0; i < m->nlink; ++i) {
    const scLink *L = &m->link[i];
    add_link_inertia(L, m->body[L->body].com,
                     (double(*)[3])(I + 9 * (size_t)L->body));
  }
  for (int bi = 0; bi < m->nbody; ++bi) {
    const double *B = I + 9 * (size_t)bi;
    double v[6] = {B[0], 0.5 * (B[1] + B[3]), 0.5 * (B[2] + B[6]), B[4],
                   0.5 * (B[5] + B[7]), B[8]};
    memcpy(m->body[bi].inertia, v, sizeof v);
  }
  free(I);
  return true;
}

// What a run cannot simulate: warnings that block `sidcar run`.
static const double kMinMass = 1e-20, kMaxMass = 1e20;      // [kg]
static const double kMinMoment = 1e-30, kMaxMoment = 1e30;  // [kg m^2]
static const double kMaxReach = 1e6;                        // [m]

static bool run_diagnostics(scLoader *ld) {
  scModel *m = ld->m;
  for (int bi = 0; bi < m->nbody; ++bi) {
    const scBody *b = &m->body[bi];
    if (b->is_world) continue;
    const scLink *L = &m->link[b->root_link];
    const scJoint *J = b->parent_joint >= 0 ? &m->joint[b->parent_joint]
                                            : NULL;
    char holder[200];
    if (J)
      snprintf(holder, sizeof holder, "the body on %s joint '%.80s'",
               sc_joint_type_names[J->type], J->name);
    else
      snprintf(holder, sizeof holder, "the root body (free: the root link "
               "is not named 'world')");
    if (!(b->mass > 0.0)) {
      if (!sc_ld_warn(ld, L->line, true, "link '%s': %s has no mass (no "
                      "<inertial> in its links); a run needs mass on every "
                      "moving body", L->name, holder))
        return false;
      continue;
    }
    // ODE divides by the mass and the moments and multiplies the mass by
    // gravity: a subnormal one is an infinite inverse, 1e308 an infinite
    // weight, and ODE asserts (tests/cli/run_fuzz.sh). No vehicle part is
    // near these bounds.
    if (!(b->mass >= kMinMass && b->mass <= kMaxMass)) {
      if (!sc_ld_warn(ld, L->line, true, "link '%s': %s has a mass of %g "
                      "kg; a run needs %g to %g kg (ODE divides by it)",
                      L->name, holder, b->mass, kMinMass, kMaxMass))
        return false;
      continue;
    }
    double ev[3];
    sc_sym3_eigenvalues(b->inertia, ev);
    if (!(ev[0] > 1e-12 * ev[2]) || !(ev[2] > 0.0)) {
      if (!sc_ld_warn(ld, L->line, true, "link '%s': %s has a singular"
                      " inertia (principal moments %g, %g, %g kg m^2); a run"
                      " needs all three > 0", L->name, holder, ev[0], ev[1],
                      ev[2]))
        return false;
    } else if (!(ev[0] >= kMinMoment && ev[2] <= kMaxMoment)) {
      if (!sc_ld_warn(ld, L->line, true, "link '%s': %s has principal "
                      "moments of inertia %g, %g, %g kg m^2; a run needs "
                      "%g to %g (ODE divides by them)", L->name, holder,
                      ev[0], ev[1], ev[2], kMinMoment, kMaxMoment))
        return false;
    }
  }
  // Far from the origin a double no longer resolves a step's motion, and
  // ODE's joint terms overflow (its quaternions turn non-finite): every
  // link frame and centre of mass within kMaxReach at the zero pose.
  for (int i = 0; i < m->nlink; ++i) {
    const scLink *L = &m->link[i];
    double c[3], far = 0.0;
    sc_quat_rotate(ld->pose0[i].q, L->inertial.p, c);
    for (int k = 0; k < 3; ++k) {
      far = fmax(far, fabs(ld->pose0[i].p[k]));
      if (L->has_inertial) far = fmax(far, fabs(ld->pose0[i].p[k] + c[k]));
      if (!isfinite(ld->pose0[i].p[k] + c[k])) far = INFINITY;
    }
    if (!(far <= kMaxReach) &&
        !sc_ld_warn(ld, L->line, true, "link '%s' (its frame or centre of "
                    "mass) is %g m from the origin at the zero pose; a run "
                    "needs every link within %g m", L->name, far, kMaxReach))
      return false;
  }
  scPose *pose = ld->pose0;
  for (int j = 0; j < m->njoint; ++j) {
    const scJoint *J = &m->joint[j];
    const scXmlElem *x = ld->joint_xml[j];
    if (J->type == SC_JOINT_PLANAR) {
      // ODE's plane-2D joint: a body on the world, moving in the world's
      // horizontal plane
      double n[3];
      sc_quat_rotate(pose[J->child].q, J->axis, n);
      bool on_world = m->body[m->link[J->parent].body].is_world;
      bool vertical = fabs(fabs(n[2]) - 1.0) < 1e-9;
      if ((!on_world || !vertical) &&
          !sc_ld_warn(ld, J->line, true, "joint '%s': a run supports a "
                      "planar joint only between the world (root link "
                      "'world') and a body moving in the world's horizontal "
                      "plane (axis = world z), as ODE's plane-2D joint; this "
                      "one %s", J->name,
                      on_world ? "has another axis" : "is not on the world"))
        return false;
    }
    const scXmlElem *mimic = sc_xml_child(x, "mimic");
    if (mimic &&
        !sc_ld_warn(ld, mimic->line, false, "joint '%s': <mimic> is ignored "
                    "(a run does not couple '%.80s' to it; sidcar:gear "
                    "couples hinges)", J->name, sc_xml_attr(mimic, "joint")))
      return false;
  }
  return true;
}

bool sc_body_build(scLoader *ld) {
  scModel *m = ld->m;
  finish_joints(m);
  ld->pose0 = malloc((size_t)m->nlink * sizeof *ld->pose0);
  if (!ld->pose0) return sc_ld_oom(ld);
  sc_model_link_poses_zero(m, ld->pose0);
  return merge(ld) && run_diagnostics(ld);
}
