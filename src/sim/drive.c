// sidcar:drive at run time: a prescribed joint motion (a shaker, a test
// bench). The joint's child is kinematic (structure.c); each step places it
// at parent * origin * motion(q) with the rate as its velocity. Inputs
// drive.<joint> [m or rad] and drive.<joint>.rate; while the model
// settles, the drive holds its position (rate 0).
#include <math.h>
#include <stdio.h>

#include "sidcar/alloc.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

typedef struct Drive {
  int joint;          // model joint index
  dBodyID body;       // kinematic child body
  int position_in;    // input id; its rate is position_in + 1
} Drive;

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  Drive *e = scs_kind_array(data, m->ndrive, sizeof *e, err);
  if (!e) return false;
  for (int i = 0; i < m->ndrive; ++i) {
    const scJoint *jt = &m->joint[m->drive[i].joint];
    e[i].joint = m->drive[i].joint;
    e[i].body = sc_sim_link_body(s, jt->child);
    char in[160];
    snprintf(in, sizeof in, "drive.%.120s", jt->name);
    scSimInputDef def = {.name = in,
                         .unit = jt->type == SC_JOINT_PRISMATIC ? "m" : "rad",
                         .lo = -HUGE_VAL, .hi = HUGE_VAL, .with_rate = true};
    if ((e[i].position_in = sc_sim_add_input(s, &def, err)) < 0) return false;
  }
  return true;
}

// Places a driven joint's child body at the prescribed position: child
// link = parent link * origin * motion(q), with the rate as its velocity.
// The parent is taken as not moving (a shaker on the ground, a bench).
static void apply_drive(scSim *s, const Drive *d) {
  const scModel *m = s->model;
  const scJoint *jt = &m->joint[d->joint];
  double position = scs_input(s, d->position_in);
  double rate = s->settling ? 0.0 : scs_input(s, d->position_in + 1);
  scPose parent = scs_link_world(s, jt->parent);
  scPose motion = sc_pose_identity();
  bool slide = (jt->type == SC_JOINT_PRISMATIC);
  if (slide) {
    for (int i = 0; i < 3; ++i) motion.p[i] = jt->axis[i] * position;
  } else {
    sc_quat_axis_angle(jt->axis, position, motion.q);
  }
  scPose origin = sc_pose_mul(&parent, &jt->origin);
  scPose child = sc_pose_mul(&origin, &motion);
  // The child link is its body's root: body frame = link * com.
  int b = m->link[jt->child].body;
  scPose com = sc_pose_identity();
  for (int i = 0; i < 3; ++i) com.p[i] = m->body[b].com[i];
  scPose bp = sc_pose_mul(&child, &com);
  scs_pose_to_ode(&bp, d->body);
  double axis_w[3];
  sc_quat_rotate(origin.q, jt->axis, axis_w);
  if (slide) {
    dBodySetLinearVel(d->body, axis_w[0] * rate, axis_w[1] * rate,
                      axis_w[2] * rate);
    dBodySetAngularVel(d->body, 0, 0, 0);
  } else {
    double w[3] = {axis_w[0] * rate, axis_w[1] * rate, axis_w[2] * rate};
    double r[3] = {bp.p[0] - child.p[0], bp.p[1] - child.p[1],
                   bp.p[2] - child.p[2]};
    dBodySetAngularVel(d->body, w[0], w[1], w[2]);
    dBodySetLinearVel(d->body, w[1] * r[2] - w[2] * r[1],
                      w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]);
  }
}

static void before(scSim *s, void *data) {
  const Drive *e = data;
  for (int i = 0; i < s->model->ndrive; ++i) apply_drive(s, &e[i]);
}

const scSimKind sc_kind_drive = {.name = "drive", .build = build,
                                 .before = before, .destroy = scs_kind_free};
