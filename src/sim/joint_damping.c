// A URDF joint's <dynamics damping>: a viscous torque or force on its
// hinge or slider, the slider's rate taken exactly (scSliderFrame).
#include <stdlib.h>

#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct JointDamping {
  dJointID joint;
  bool slider;
  scSliderFrame slider_frame; // slider: position and exact rate
  double damping; // [N m s/rad or N s/m]
} JointDamping;

static void apply(void *element, double dt) {
  (void)dt;
  JointDamping *d = element;
  if (d->slider) {
    double x, v; // ODE's own slider rate leaves out the rotation terms
    sc_slider_frame_read(&d->slider_frame, &x, &v);
    dJointAddSliderForce(d->joint, -d->damping * v);
  } else
    dJointAddHingeTorque(d->joint, -d->damping * dJointGetHingeAngleRate(d->joint));
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  JointDamping *e = scs_kind_array(data, m->njoint, sizeof *e, err);
  if (!e) return false;
  for (int j = 0, n = 0; j < m->njoint; ++j) {
    const scJoint *jt = &m->joint[j];
    if (!(jt->damping > 0.0) || !s->joint_id[j]) continue;
    JointDamping *jd = &e[n++];
    jd->joint = s->joint_id[j];
    jd->slider = (jt->type == SC_JOINT_PRISMATIC);
    if (jd->slider) sc_slider_frame_init(&jd->slider_frame, jd->joint);
    jd->damping = jt->damping;
    if (!sc_sim_add_force(s, "joint_damping", apply, jd, NULL, 0, NULL, NULL,
                          err))
      return false;
  }
  return true;
}

const scSimKind sc_kind_joint_damping = {.name = "joint damping",
                                         .build = build, .destroy = scs_kind_free};
