// sc_sim_spin: start a gear train at speed. Every body gets a rigid
// rotation (a point on its axis and an angular velocity), passed on from a
// body to the bodies hinged on it (relative rate 0), across gears, and
// across clutches that are engaged (capacity > 0) when it is called.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"

typedef struct Screw {
  bool set;
  double p[3]; // a point on the axis [m]
  double w[3]; // angular velocity [rad/s]
} Screw;

static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

bool sc_sim_spin(scSim *s, int joint, double rate, scError *err) {
  const scModel *m = s->model;
  if (joint < 0 || joint >= m->njoint || !s->joint_id[joint] ||
      dJointGetType(s->joint_id[joint]) != dJointTypeHinge ||
      scs_link_body(s, m->joint[joint].parent)) {
    sc_error_set(err, "spin: joint '%s' is not a simulated hinge on the "
                      "world", (joint >= 0 && joint < m->njoint)
                                   ? m->joint[joint].name : "?");
    return false;
  }
  Screw *sc = calloc((size_t)m->nbody, sizeof *sc);
  if (!sc) {
    sc_error_set(err, "out of memory");
    return false;
  }
  double p[3], a[3];
  scs_joint_line(s, joint, p, a);
  int b0 = m->link[m->joint[joint].child].body;
  sc[b0].set = true;
  memcpy(sc[b0].p, p, sizeof p);
  for (int k = 0; k < 3; ++k) sc[b0].w[k] = rate * a[k];
  for (bool grew = true; grew;) {
    grew = false;
    for (int c = 0; c < m->nclutch; ++c) { // across an engaged clutch
      if (!scs_clutch_engaged(s, c)) continue;
      const int js[2] = {m->clutch[c].joint1, m->clutch[c].joint2};
      for (int e = 0; e < 2; ++e) {
        int from = m->link[m->joint[js[e]].child].body;
        int to = m->link[m->joint[js[1 - e]].child].body;
        if (!sc[from].set || sc[to].set) continue;
        double pt[3], at[3];
        scs_joint_line(s, js[1 - e], pt, at);
        sc[to].set = true; // the same angular velocity, about its own hinge
        memcpy(sc[to].p, pt, sizeof pt);
        memcpy(sc[to].w, sc[from].w, sizeof sc[to].w);
        grew = true;
      }
    }
    for (int j = 0; j < m->njoint; ++j) { // hinged on a turning body
      int pb = m->link[m->joint[j].parent].body;
      int cb = m->link[m->joint[j].child].body;
      if (sc[pb].set && !sc[cb].set && s->body[cb]) {
        sc[cb] = sc[pb];
        grew = true;
      }
    }
    for (int g = 0; g < m->ngear; ++g) { // across a mesh, either way
      const scGear *gr = &m->gear[g];
      int b1 = m->link[m->joint[gr->joint1].child].body;
      int b2 = m->link[m->joint[gr->joint2].child].body;
      double p1[3], a1[3], p2[3], a2[3];
      scs_joint_line(s, gr->joint1, p1, a1);
      scs_joint_line(s, gr->joint2, p2, a2);
      if (sc[b1].set && !sc[b2].set) {
        double r2 = gr->ratio * dot3(sc[b1].w, a1);
        sc[b2].set = true;
        memcpy(sc[b2].p, p2, sizeof p2);
        for (int k = 0; k < 3; ++k) sc[b2].w[k] = r2 * a2[k];
        grew = true;
      } else if (sc[b2].set && !sc[b1].set) {
        double r1 = dot3(sc[b2].w, a2) / gr->ratio;
        sc[b1].set = true;
        memcpy(sc[b1].p, p1, sizeof p1);
        for (int k = 0; k < 3; ++k) sc[b1].w[k] = r1 * a1[k];
        grew = true;
      }
    }
  }
  for (int b = 0; b < m->nbody; ++b) {
    dBodyID id = s->body[b];
    if (!sc[b].set || !id || dBodyIsKinematic(id)) continue;
    const dReal *c = dBodyGetPosition(id);
    double r[3] = {c[0] - sc[b].p[0], c[1] - sc[b].p[1], c[2] - sc[b].p[2]};
    const double *w = sc[b].w;
    double v[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                   w[0] * r[1] - w[1] * r[0]};
    dBodySetAngularVel(id, w[0], w[1], w[2]);
    dBodySetLinearVel(id, v[0], v[1], v[2]);
    memcpy(s->vel_prev[b], v, sizeof v);
  }
  free(sc);
  // The crank torques' recorded speed, for a row taken before the next step.
  for (int i = 0; i < m->ncrank_torque; ++i)
    if (s->crank[i].joint)
      s->crank[i].rpm = dJointGetHingeAngleRate(s->crank[i].joint) * 30.0 / M_PI;
  scs_clutches_refresh(s);
  return true;
}
