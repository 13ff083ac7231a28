// sidcar:gear on ODE's transmission joint (dJointCreateTransmission,
// parallel-axes mode): one external mesh between the child bodies of two
// hinges with parallel, distinct axes. ODE's constraint is on the bodies'
// absolute rotations, so the gear housing is the world: the model's root
// must be the fixed ground, and "joint rate" below means the child body's
// rate about the joint axis relative to the world (the joint rate itself
// when the joint's parent is fixed to the world). See docs/driveline.md.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sim_internal.h"

void scs_joint_line(const scSim *s, int joint, double p[3], double a[3]) {
  const scJoint *jt = &s->model->joint[joint];
  dJointID id = s->joint_id[joint];
  if (id && dJointGetType(id) == dJointTypeHinge) {
    dVector3 pp, aa;
    dJointGetHingeAnchor(id, pp);
    dJointGetHingeAxis(id, aa);
    for (int i = 0; i < 3; ++i) p[i] = pp[i], a[i] = aa[i];
    return;
  }
  // A driven joint has no ODE joint: its line at the zero configuration
  // (a drive's parent does not move).
  const scPose *cw = &s->link_zero[jt->child];
  sc_quat_rotate(cw->q, jt->axis, a);
  for (int i = 0; i < 3; ++i) p[i] = cw->p[i];
}

bool scs_build_gears(scSim *s, scError *err) {
  const scModel *m = s->model;
  for (int i = 0; i < m->ngear; ++i) {
    const scGear *g = &m->gear[i];
    const scJoint *j1 = &m->joint[g->joint1], *j2 = &m->joint[g->joint2];
    if (!sc_model_root_is_world(m)) {
      sc_error_set(err, "%s:%d: gear '%s': the gear housing is the world: "
                        "the root link must be 'world' (the fixed ground)",
                   m->path, g->line, g->name);
      return false;
    }
    dBodyID b1 = scs_link_body(s, j1->child), b2 = scs_link_body(s, j2->child);
    if (!b1 || !b2 || b1 == b2) {
      sc_error_set(err, "%s:%d: gear '%s': joints '%s' and '%s' must turn two "
                        "different moving bodies", m->path, g->line, g->name,
                   j1->name, j2->name);
      return false;
    }
    double p1[3], a1[3], p2[3], a2[3];
    scs_joint_line(s, g->joint1, p1, a1);
    scs_joint_line(s, g->joint2, p2, a2);
    double c[3] = {a1[1] * a2[2] - a1[2] * a2[1], a1[2] * a2[0] - a1[0] * a2[2],
                   a1[0] * a2[1] - a1[1] * a2[0]};
    double dot = a1[0] * a2[0] + a1[1] * a2[1] + a1[2] * a2[2];
    if (sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) > 1e-9) {
      sc_error_set(err, "%s:%d: gear '%s': the axes of '%s' and '%s' are not "
                        "parallel (only parallel-axis gears are simulated)",
                   m->path, g->line, g->name, j1->name, j2->name);
      return false;
    }
    // Anchor 2 on axis 2 in the plane of anchor 1, normal to the axes.
    double d[3], along = 0.0, dist = 0.0;
    for (int k = 0; k < 3; ++k) along += (p2[k] - p1[k]) * a1[k];
    for (int k = 0; k < 3; ++k) {
      d[k] = p2[k] - p1[k] - along * a1[k];
      dist += d[k] * d[k];
    }
    dist = sqrt(dist);
    if (!(dist > 1e-6)) {
      sc_error_set(err, "%s:%d: gear '%s': '%s' and '%s' are coaxial; a mesh "
                        "needs two axes apart (the centre distance)", m->path,
                   g->line, g->name, j1->name, j2->name);
      return false;
    }
    // Joint rates r_i = w_i . a_i; ODE's one external mesh gives
    // w2 . a1 = -rho w1 . a1, so r2 = ratio r1 needs rho = -ratio sign(dot).
    double rho = -g->ratio * (dot > 0 ? 1.0 : -1.0);
    if (!(rho > 0.0)) {
      sc_error_set(err, "%s:%d: gear '%s': ratio %g turns both shafts the "
                        "same way; one mesh of parallel axes turns them "
                        "opposite (give a negative ratio, or two gears)",
                   m->path, g->line, g->name, g->ratio);
      return false;
    }
    dJointID id = dJointCreateTransmission(s->world, s->joints);
    dJointAttach(id, b1, b2);
    dJointSetTransmissionMode(id, dTransmissionParallelAxes);
    dJointSetTransmissionAnchor1(id, p1[0], p1[1], p1[2]);
    dJointSetTransmissionAnchor2(id, p1[0] + d[0], p1[1] + d[1], p1[2] + d[2]);
    dJointSetTransmissionAxis(id, a1[0], a1[1], a1[2]);
    dJointSetTransmissionRatio(id, rho);
    // ODE's backlash is a length at the pitch point, free for |delta| <
    // backlash: the total play at gear 2 is 2 backlash / r2, r2 =
    // dist / (1 + rho).
    if (g->backlash > 0.0)
      dJointSetTransmissionBacklash(id, 0.5 * g->backlash * dist / (1.0 + rho));
    s->gear[i] = id;
  }
  return true;
}
