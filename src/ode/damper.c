// A shock absorber on a slider or hinge axis (see sidcar/damper.h).
#include "sidcar/damper.h"

#include <math.h>
#include <string.h>

#include "rotation.h"

bool sc_damper_curve_check(const scCurve *c, scError *err) {
  if (!sc_curve_validate(c, err)) return false;
  if (c->kind == SC_CURVE_LINEAR) {
    if (c->compression.enabled || c->rebound.enabled) {
      sc_error_set(err, "a damper curve has no stops");
      return false;
    }
    return true;
  }
  double fbig = 0.0;
  for (size_t i = 0; i < c->count; ++i) {
    if (i > 0 && c->f[i] < c->f[i - 1]) {
      sc_error_set(err, "F must not decrease (a damper only dissipates): "
                   "point %zu has F = %g after %g", i + 1, c->f[i],
                   c->f[i - 1]);
      return false;
    }
    fbig = fmax(fbig, fabs(c->f[i]));
  }
  // F(0) = 0 and monotone: F(v) v >= 0 everywhere.
  if (fabs(c->table_f0) > 1e-12 * fbig) {
    sc_error_set(err, "the curve must pass through 0:0 (F(0) = %g)",
                 c->table_f0);
    return false;
  }
  return true;
}

double sc_damper_curve_max_slope(const scCurve *c) {
  if (c->kind == SC_CURVE_LINEAR) return c->k;
  double worst = 0.0, tan;
  for (size_t i = 0; i + 1 < c->count; ++i) {
    // The Hermite tangent is a quadratic in t: its ends are the knot
    // slopes, and a concave one peaks at -B / 2A inside.
    double m0 = c->slope[i], m1 = c->slope[i + 1];
    double w = c->x[i + 1] - c->x[i], d = (c->f[i + 1] - c->f[i]) / w;
    double A = 3.0 * (m0 + m1 - 2.0 * d), B = 6.0 * d - 4.0 * m0 - 2.0 * m1;
    worst = fmax(worst, fmax(m0, m1));
    if (A < 0.0) {
      double t = -B / (2.0 * A);
      if (t > 0.0 && t < 1.0) {
        sc_curve_eval(c, c->x[i] + t * w, &tan);
        worst = fmax(worst, tan);
      }
    }
  }
  return worst;
}

bool sc_ode_damper_init(scOdeDamper *d, dJointID joint, const scCurve *curve,
                        scError *err) {
  if (!joint) {
    sc_error_set(err, "damper: joint is 0");
    return false;
  }
  dJointType type = dJointGetType(joint);
  if (type != dJointTypeHinge && type != dJointTypeSlider) {
    sc_error_set(err, "damper: joint must be a hinge or a slider (ODE joint "
                 "type %d)", (int)type);
    return false;
  }
  if (!curve) {
    sc_error_set(err, "damper: curve is NULL");
    return false;
  }
  if (!sc_damper_curve_check(curve, err)) {
    sc_error_prefix(err, "damper");
    return false;
  }
  memset(d, 0, sizeof *d);
  d->joint = joint;
  d->slider = type == dJointTypeSlider;
  d->curve = curve;
  if (d->slider) sc_slider_frame_init(&d->slider_frame, joint);
  return true;
}

void sc_ode_damper_apply(scOdeDamper *d, double dt) {
  (void)dt;
  double x, tan;
  if (d->slider)
    sc_slider_frame_read(&d->slider_frame, &x, &d->rate);
  else
    d->rate = (double)dJointGetHingeAngleRate(d->joint);
  d->force = sc_curve_eval_hint(d->curve, d->rate, &tan, &d->hint);
  if (d->slider)
    dJointAddSliderForce(d->joint, (dReal)-d->force);
  else
    dJointAddHingeTorque(d->joint, (dReal)-d->force);
}

// Moment of inertia of body b about the line through p along unit a.
static double line_inertia(dBodyID b, const double p[3], const double a[3]) {
  dMass m;
  dBodyGetMass(b, &m);
  const dReal *r = dBodyGetRotation(b), *c = dBodyGetPosition(b);
  double R[9], ab[3], arm[3], ra[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[3 * i + j] = (double)r[4 * i + j];
  sc_rot_tmul_v(R, a, ab);
  double iaa = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) iaa += ab[i] * (double)m.I[4 * i + j] * ab[j];
  for (int i = 0; i < 3; ++i) arm[i] = (double)c[i] - p[i];
  sc_vec3_cross(arm, a, ra);
  return iaa + (double)m.mass * sc_vec3_dot(ra, ra);
}

double sc_ode_damper_mass(const scOdeDamper *d) {
  return sc_ode_joint_axis_mass(d->joint, d->slider);
}

double sc_ode_joint_axis_mass(dJointID joint, bool slider) {
  double m[2] = {0.0, 0.0}, p[3] = {0, 0, 0}, a[3] = {0, 0, 1};
  if (!slider) {
    dVector3 anchor, axis;
    dJointGetHingeAnchor(joint, anchor);
    dJointGetHingeAxis(joint, axis);
    for (int i = 0; i < 3; ++i) p[i] = anchor[i], a[i] = axis[i];
  }
  for (int k = 0; k < 2; ++k) {
    dBodyID b = dJointGetBody(joint, k);
    if (!b || dBodyIsKinematic(b)) continue; // the world: infinite
    if (slider) {
      dMass mass;
      dBodyGetMass(b, &mass);
      m[k] = (double)mass.mass;
    } else {
      m[k] = line_inertia(b, p, a);
    }
  }
  if (m[0] > 0.0 && m[1] > 0.0) return m[0] * m[1] / (m[0] + m[1]);
  return m[0] > 0.0 ? m[0] : m[1];
}

double sc_ode_damper_dt_limit(const scOdeDamper *d) {
  double c = sc_damper_curve_max_slope(d->curve);
  return c > 0.0 ? 2.0 * sc_ode_damper_mass(d) / c : INFINITY;
}

static void damper_fn(void *element, double dt) {
  sc_ode_damper_apply(element, dt);
}

int sc_force_registry_add_damper(scForceRegistry *r, const char *name,
                                 scOdeDamper *d) {
  if (!d) return -1;
  return sc_force_registry_add(r, name, damper_fn, d, NULL, 0, NULL, NULL);
}
