// sc_sim_spin: start a gear train at speed. Every body gets a rigid
// motion (angular velocity and the velocity of the world origin), passed
// on from a body to the bodies hinged on it (relative rate 0), across
// engaged gears (rates relative to their housing), and across clutches
// that are engaged (capacity > 0) when it is called.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/vec3.h"
#include "sim_internal.h"

typedef struct Screw {
  bool set;
  double w[3];  // angular velocity [rad/s]
  double v0[3]; // velocity of the point at the world origin [m/s]
} Screw;

// Adds a rotation w about the line through p.
static void add_rotation(Screw *sc, const double w[3], const double p[3]) {
  for (int k = 0; k < 3; ++k) sc->w[k] += w[k];
  sc->v0[0] -= w[1] * p[2] - w[2] * p[1];
  sc->v0[1] -= w[2] * p[0] - w[0] * p[2];
  sc->v0[2] -= w[0] * p[1] - w[1] * p[0];
}

bool sc_sim_spin(scSim *s, int joint, double rate, scError *err) {
  const scModel *m = s->model;
  if (joint < 0 || joint >= m->njoint || !s->joint_id[joint] ||
      dJointGetType(s->joint_id[joint]) != dJointTypeHinge ||
      sc_sim_link_body(s, m->joint[joint].parent)) {
    sc_error_set(err, "spin: joint '%s' is not a simulated hinge on the "
                      "world", (joint >= 0 && joint < m->njoint)
                                   ? m->joint[joint].name : "?");
    return false;
  }
  Screw *sc = sc_calloc((size_t)m->nbody, sizeof *sc);
  if (!sc) {
    sc_error_set(err, "out of memory");
    return false;
  }
  double p[3], a[3];
  scs_joint_line(s, joint, p, a);
  int b0 = m->link[m->joint[joint].child].body;
  sc[b0].set = true;
  for (int k = 0; k < 3; ++k) a[k] *= rate;
  add_rotation(&sc[b0], a, p);
  // Gears in a moving housing wait for it (lenient: it stays at rest).
  bool lenient = false;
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
        add_rotation(&sc[to], sc[from].w, pt);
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
      int h = scs_gear_housing(s, g);
      if (!scs_gear_engaged(s, g) || sc[b1].set == sc[b2].set ||
          (s->body[h] && !sc[h].set && !lenient))
        continue;
      Screw zero = {false, {0, 0, 0}, {0, 0, 0}};
      const Screw *hs = sc[h].set ? &sc[h] : &zero;
      double p1[3], a1[3], p2[3], a2[3], w[3], rel[3];
      scs_joint_line(s, gr->joint1, p1, a1);
      scs_joint_line(s, gr->joint2, p2, a2);
      bool fwd = sc[b1].set;
      int to = fwd ? b2 : b1;
      for (int k = 0; k < 3; ++k) rel[k] = sc[fwd ? b1 : b2].w[k] - hs->w[k];
      double r = fwd ? gr->ratio * sc_vec3_dot(rel, a1) : sc_vec3_dot(rel, a2) / gr->ratio;
      for (int k = 0; k < 3; ++k) w[k] = r * (fwd ? a2 : a1)[k];
      sc[to] = *hs;
      sc[to].set = true;
      add_rotation(&sc[to], w, fwd ? p2 : p1);
      grew = true;
    }
    if (!grew && !lenient) lenient = grew = true;
  }
  for (int b = 0; b < m->nbody; ++b) {
    dBodyID id = s->body[b];
    // a reduced rotor's kinematic body too (rotors.c reads it back)
    if (!sc[b].set || !id ||
        (dBodyIsKinematic(id) && !s->model->body[b].rotor))
      continue;
    scs_set_body_motion(s, b, sc[b].w, sc[b].v0);
  }
  free(sc);
  scs_restart_kinds(s); // the new rates did not turn anything yet
  return true;
}
