// The SID law: one channel, one step. See sid.h for the equations.
#include "sidcar/sid.h"

#include <math.h>
#include <string.h>

// Eq. (25): the normalisation's denominator never drops below this.
static const double kNormFloor = 1e-4;
// Below this |x| [m or rad] the secant is replaced by the tangent at 0.
static const double kSecantTiny = 1e-12;

const char *const sc_sid_stiffness_names[] = {
    [SC_SID_SECANT] = "secant",
    [SC_SID_TANGENT] = "tangent",
    [SC_SID_FIXED] = "fixed",
    NULL,
};

const char *const sc_sid_scheme_names[] = {
    [SC_SID_EXACT] = "exact",
    [SC_SID_PAPER] = "paper",
    [SC_SID_REVERSAL] = "reversal",
    [SC_SID_LADDER] = "ladder",
    [SC_SID_TRACKING] = "tracking",
    NULL,
};

// Not offered in files or on the command line (sid.h).
static const char kViscousName[] = "viscous";

const char *sc_sid_stiffness_name(scSidStiffness s) {
  switch (s) {
  case SC_SID_SECANT:
  case SC_SID_TANGENT:
  case SC_SID_FIXED:
    return sc_sid_stiffness_names[s];
  }
  return NULL;
}

const char *sc_sid_scheme_name(scSidScheme s) {
  switch (s) {
  case SC_SID_EXACT:
  case SC_SID_PAPER:
  case SC_SID_REVERSAL:
  case SC_SID_LADDER:
  case SC_SID_TRACKING:
    return sc_sid_scheme_names[s];
  case SC_SID_VISCOUS:
    return kViscousName;
  }
  return NULL;
}

bool sc_sid_stiffness_from_name(const char *name, scSidStiffness *out) {
  for (int i = 0; name && sc_sid_stiffness_names[i]; ++i) {
    if (strcmp(name, sc_sid_stiffness_names[i]) == 0) {
      *out = (scSidStiffness)i;
      return true;
    }
  }
  return false;
}

bool sc_sid_scheme_from_name(const char *name, scSidScheme *out) {
  for (int i = 0; name && sc_sid_scheme_names[i]; ++i) {
    if (strcmp(name, sc_sid_scheme_names[i]) == 0) {
      *out = (scSidScheme)i;
      return true;
    }
  }
  if (name && strcmp(name, kViscousName) == 0) {
    *out = SC_SID_VISCOUS;
    return true;
  }
  return false;
}

void sc_sid_fill_defaults(scSidParams *p) {
  if (isnan(p->omega2)) p->omega2 = p->omega1; // eq. (26)
}

scSidParams sc_sid_default(double k, double loss, double omega) {
  scSidParams p;
  memset(&p, 0, sizeof p);
  p.curve = sc_curve_linear(k);
  p.loss = loss;
  p.omega1 = omega;
  p.omega2 = SC_SID_UNSET;
  p.stiffness = SC_SID_SECANT;
  p.fixed_ks = 0.0;
  p.scheme = SC_SID_EXACT;
  p.states = SC_SID_LADDER_STATES;
  sc_sid_fill_defaults(&p);
  return p;
}

// A parameter's name in messages: before NAME after (sid.h).
typedef struct Naming {
  const char *before, *after;
} Naming;

static bool nonneg(double v, const char *name, Naming n, scError *err) {
  if (isfinite(v) && v >= 0.0) return true;
  sc_error_set(err, "%s%s%s must be %s (got %g)", n.before, name, n.after,
               isfinite(v) ? ">= 0" : "finite", v);
  return false;
}

// SC_SID_LADDER's own rules: its arms and its band [omega1, omega2].
static bool ladder_valid(const scSidParams *p, Naming n, scError *err) {
  if (p->states < 1 || p->states > SC_SID_LADDER_MAX) {
    sc_error_set(err, "%sstates%s must be 1..%d for scheme ladder (got %d)",
                 n.before, n.after, SC_SID_LADDER_MAX, p->states);
    return false;
  }
  if (!(p->omega1 > 0.0) || !(p->omega2 > p->omega1)) {
    sc_error_set(err, "scheme ladder fits its arms to the band %somega1%s .. "
                 "%somega2%s [1/s]: needs 0 < omega1 < omega2 (got %g .. %g)",
                 n.before, n.after, n.before, n.after, p->omega1, p->omega2);
    return false;
  }
  double r[SC_SID_LADDER_MAX], a[SC_SID_LADDER_MAX];
  if (!sc_sid_ladder_fit(p->omega1, p->omega2, p->states, r, a)) {
    sc_error_set(err, "scheme ladder: %d %sstates%s cannot fit the band %g .. "
                 "%g 1/s with passive arms (try fewer states or a wider band)",
                 p->states, n.before, n.after, p->omega1, p->omega2);
    return false;
  }
  return true;
}

bool sc_sid_validate_as(const scSidParams *p, const char *before,
                        const char *after, scError *err) {
  Naming n = {before ? before : "", after ? after : ""};
  if (!nonneg(p->loss, "loss", n, err) ||
      !nonneg(p->omega1, "omega1", n, err) ||
      !nonneg(p->omega2, "omega2", n, err))
    return false;
  if (!sc_sid_stiffness_name(p->stiffness)) {
    sc_error_set(err, "%sstiffness%s must be secant, tangent or fixed",
                 n.before, n.after);
    return false;
  }
  if (p->stiffness == SC_SID_FIXED && !nonneg(p->fixed_ks, "ks", n, err))
    return false;
  if (!sc_sid_scheme_name(p->scheme)) {
    sc_error_set(err, "%sscheme%s must be exact, paper, reversal, ladder, "
                 "tracking or viscous", n.before, n.after);
    return false;
  }
  if (p->scheme == SC_SID_TRACKING && !(p->omega1 > 0.0)) {
    sc_error_set(err, "scheme tracking needs %somega1%s > 0, the lowest "
                 "frequency it tracks [1/s] (got %g)", n.before, n.after,
                 p->omega1);
    return false;
  }
  if (p->scheme == SC_SID_LADDER && !ladder_valid(p, n, err)) return false;
  if (p->curve.kind == SC_CURVE_LINEAR && !nonneg(p->curve.k, "k", n, err))
    return false;
  return sc_curve_validate(&p->curve, err);
}

bool sc_sid_validate(const scSidParams *p, scError *err) {
  return sc_sid_validate_as(p, NULL, NULL, err);
}

scSidState sc_sid_state_zero(void) {
  scSidState s;
  memset(&s, 0, sizeof s);
  s.decay2 = 1.0;
  return s;
}

scSidState sc_sid_state_settled(const scSidParams *p, double x0) {
  scSidState s = sc_sid_state_zero();
  s.started = true;
  s.decay2 = 0.0; // "for ever": the normalisation is exactly omega_2
  s.t = INFINITY;
  for (int i = 0; i < 3; ++i) s.rev[i] = x0; // at rest there for ever
  s.rest = s.ext = x0;
  for (int i = 0; i < SC_SID_LADDER_MAX; ++i) s.arm[i] = x0; // relaxed
  if (p->scheme == SC_SID_REVERSAL || p->scheme == SC_SID_LADDER)
    return s; // y = 0
  if (p->scheme == SC_SID_TRACKING) {
    s.z = x0; // the running mean; y = 0, nothing tracked yet
    return s;
  }
  if (p->omega2 > 0.0) {
    s.z = x0 / p->omega2;
  } else if (p->omega1 > 0.0) {
    s.y = x0 / p->omega1;
  }
  return s;
}

scSidState sc_sid_state_start(const scSidParams *p, double x0) {
  if (p->scheme == SC_SID_REVERSAL || p->scheme == SC_SID_LADDER ||
      p->scheme == SC_SID_TRACKING)
    return sc_sid_state_settled(p, x0);
  return sc_sid_state_zero();
}

// (1 - exp(-w h)) / w, the step's integral of exp(-w tau), and exp(-w h).
static void exp_coefficients(double w, double h, double *e, double *phi) {
  if (w == 0.0) {
    *e = 1.0;
    *phi = h;
    return;
  }
  double em1 = expm1(-w * h);
  *e = 1.0 + em1;
  *phi = -em1 / w;
}

// SC_SID_LADDER's fit and its step factors (sid_ladder.h) for this dt.
static void refresh_ladder(const scSidParams *p, scSidState *s, double dt) {
  s->c_states = 0; // no arms unless the fit succeeds (validated params do)
  if (!sc_sid_ladder_fit(p->omega1, p->omega2, p->states, s->c_rate,
                         s->c_weight))
    return;
  s->c_states = p->states;
  for (int i = 0; i < p->states; ++i) {
    double e, phi;
    exp_coefficients(s->c_rate[i], dt, &e, &phi);
    s->c_ladder_e[i] = e;
    s->c_ladder_g[i] = e * dt - phi;
  }
}

static void refresh_cache(const scSidParams *p, scSidState *s, double dt) {
  bool ladder_keyed = p->scheme != SC_SID_LADDER || s->c_states == p->states;
  if (s->c_dt == dt && s->c_omega1 == p->omega1 &&
      s->c_omega2 == p->omega2 && ladder_keyed)
    return;
  s->c_dt = dt;
  s->c_omega1 = p->omega1;
  s->c_omega2 = p->omega2;
  if (p->scheme == SC_SID_LADDER) refresh_ladder(p, s, dt);
  exp_coefficients(p->omega1, dt, &s->c_e1, &s->c_phi1);
  exp_coefficients(p->omega2, dt, &s->c_e2, &s->c_phi2);
  s->c_visc = p->scheme == SC_SID_VISCOUS
                  ? sc_sid_damping_stiffness(p, 0.0) * p->loss /
                        SC_SID_VISCOUS_OMEGA
                  : 0.0;
}

double sc_sid_damping_stiffness(const scSidParams *p, double x) {
  switch (p->stiffness) {
  case SC_SID_FIXED:
    return p->fixed_ks;
  case SC_SID_TANGENT: {
    double df;
    sc_curve_eval(&p->curve, x, &df);
    return fabs(df);
  }
  case SC_SID_SECANT:
  default:
    break;
  }
  double df0;
  sc_curve_eval(&p->curve, 0.0, &df0);
  if (fabs(x) < kSecantTiny) return fabs(df0);
  return fabs((sc_curve_force(&p->curve, x) - sc_curve_force_at_zero(&p->curve)) / x);
}

static double sign0(double v) { return (v > 0.0) - (v < 0.0); }

// SC_SID_REVERSAL's mean of the motion: from the last three major reversal
// points r0 (newest), r1, r2 the mean m with r0 - m = -q (r1 - m), q the
// ratio of the last two half-cycles (exact for a steady motion, q = 1,
// and for a geometric decay or growth about a constant mean); the rest
// position until three are known.
static double reversal_mean(const scSidState *s) {
  if (s->nrev < 3) return s->rest;
  double d1 = s->rev[0] - s->rev[1], d2 = s->rev[1] - s->rev[2];
  if (!(d1 * d2 < 0.0)) return 0.5 * (s->rev[0] + s->rev[1]);
  double q = -d1 / d2;
  return (s->rev[0] + q * s->rev[1]) / (1.0 + q);
}

// SC_SID_REVERSAL's y over one step (x held over it): the integral of x
// minus the mean, restarted at a major reversal. While the motion does not
// reverse (before the first reversal, or for longer than 1.5 of the last
// half-cycle: it has become quasi-static, a sag under a load) y also leaks
// at omega_1, as the paper's y does always: a monotone motion cannot ramp
// y up, and the element relaxes to rest (its damping sqrt(|y v|) would
// else act as a friction, k tg times the sag, on the slow motion).
static void reversal_step(scSidState *s, double x, double dt) {
  s->t_rev += dt;
  bool quasi_static = s->nrev == 0 || s->t_rev > 1.5 * s->half;
  if (quasi_static) s->y = s->c_e1 * s->y + s->c_phi1 * (x - reversal_mean(s));
  else s->y += (x - reversal_mean(s)) * dt;
  if (s->dir >= 0 && x >= s->ext) { // the extreme moves on (or starts up)
    s->ext = x;
    s->y_ext = s->y;
    if (s->dir == 0 && x > s->rev[0]) s->dir = 1;
  }
  if (s->dir <= 0 && x <= s->ext) {
    s->ext = x;
    s->y_ext = s->y;
    if (s->dir == 0 && x < s->rev[0]) s->dir = -1;
  }
  double back = fabs(x - s->ext), excursion = fabs(s->ext - s->rev[0]);
  if (s->dir == 0 || !(back > SC_SID_REVERSAL_RHO * excursion) || !(back > 0.0))
    return;
  // A major reversal at the extreme: it becomes the newest reversal point
  // and y restarts there (the integral since the extreme).
  s->rev[2] = s->rev[1];
  s->rev[1] = s->rev[0];
  s->rev[0] = s->ext;
  if (s->nrev < 3) s->nrev++;
  s->y -= s->y_ext;
  s->half = s->t_rev;
  s->t_rev = 0.0;
  s->dir = -s->dir;
  s->ext = x;
  s->y_ext = s->y;
}


// SC_SID_TRACKING over one step: the running mean m (in z), the strain
// integral y about it, the running means of v^2 and y^2 and from them the
// tracked frequency w_hat (sid.h). Explicit: w_hat <= 0.5 / dt keeps
// every factor's rate times dt <= 0.1. Returns the frequency the damping
// divides by [rad/s], at least omega_1; 0 while nothing is tracked.
static double tracking_step(const scSidParams *p, scSidState *s, double x,
                            double v, double dt) {
  double w = s->west > p->omega1 ? s->west : p->omega1;
  double wdt = w * dt;
  if (wdt > 0.5) wdt = 0.5; // an omega_1 above 0.5 / dt: rates held stable
  s->z += SC_SID_TRACKING_MEAN_RATE * wdt * (x - s->z);
  s->y = (1.0 - SC_SID_TRACKING_LEAK_RATE * wdt) * s->y + dt * (x - s->z);
  double b = SC_SID_TRACKING_ESTIMATE_RATE * wdt;
  s->ev += b * (v * v - s->ev);
  s->ey += b * (s->y * s->y - s->ey);
  if (!(s->ev > 0.0) || !(s->ey > 0.0)) {
    s->west = 0.0;
    return 0.0;
  }
  // For a tone x = X sin(w t), m following at c_m w and y leaking at c_y w
  // give |y| = X / (w sqrt((1 + c_m^2) (1 + c_y^2))) (two first-order
  // lags): (<v^2> / <y^2>)^(1/4) is w ((1 + c_m^2) (1 + c_y^2))^(1/4).
  static const double kBias2 =
      (1.0 + SC_SID_TRACKING_MEAN_RATE * SC_SID_TRACKING_MEAN_RATE) *
      (1.0 + SC_SID_TRACKING_LEAK_RATE * SC_SID_TRACKING_LEAK_RATE);
  s->west = sqrt(sqrt(s->ev / (s->ey * kBias2)));
  if (!(s->west * dt < 0.5)) s->west = 0.5 / dt; // NaN too
  return s->west > p->omega1 ? s->west : p->omega1;
}

scSidForce sc_sid_step(const scSidParams *p, scSidState *s, double x,
                       double v, double dt) {
  refresh_cache(p, s, dt);
  if (!s->started) {
    s->started = true;
    s->decay2 = 1.0;
  }
  s->t += dt;
  if (p->scheme == SC_SID_VISCOUS) { // the baseline: no y, no z
    scSidForce out;
    double df;
    out.spring = sc_curve_eval_hint(&p->curve, x, &df, &s->c_table_hint);
    out.damping = s->c_visc * v;
    out.total = out.spring + out.damping;
    return out;
  }
  double ladder = 0.0; // SC_SID_LADDER: sum_i a_i (x - u_i)
  double tracked = 0.0; // SC_SID_TRACKING: w_hat [rad/s]
  if (p->scheme == SC_SID_TRACKING) {
    tracked = tracking_step(p, s, x, v, dt);
  } else if (p->scheme == SC_SID_LADDER) {
    ladder = sc_sid_ladder_step(s->c_weight, s->c_ladder_e, s->c_ladder_g,
                                s->c_states, s->arm, x, v);
  } else if (p->scheme == SC_SID_REVERSAL) {
    reversal_step(s, x, dt);
  } else {
    // exp(-omega_2 t), advanced by one factor a step; flushed to 0 before
    // it can reach denormals (1 - decay2 is then exactly 1).
    s->decay2 *= s->c_e2;
    if (s->decay2 < 1e-20) s->decay2 = 0.0;
    double zbar = 0.0;
    if (p->omega2 > 0.0) {
      if (p->scheme == SC_SID_PAPER) s->z += (-s->z * p->omega2 + x) * dt;
      else s->z = s->c_e2 * s->z + s->c_phi2 * x;
      double norm = 1.0 - s->decay2;
      zbar = s->z * p->omega2 / (norm > kNormFloor ? norm : kNormFloor);
    }
    if (p->scheme == SC_SID_PAPER) s->y += (-s->y * p->omega1 + x - zbar) * dt;
    else s->y = s->c_e1 * s->y + s->c_phi1 * (x - zbar);
  }

  scSidForce out;
  double tangent;
  out.spring = sc_curve_eval_hint(&p->curve, x, &tangent, &s->c_table_hint);
  double ks;
  if (p->stiffness == SC_SID_SECANT) {
    if (fabs(x) < kSecantTiny) {
      ks = sc_sid_damping_stiffness(p, 0.0);
    } else {
      ks = fabs((out.spring - sc_curve_force_at_zero(&p->curve)) / x);
    }
  } else if (p->stiffness == SC_SID_TANGENT) {
    ks = fabs(tangent);
  } else {
    ks = p->fixed_ks;
  }
  if (p->scheme == SC_SID_LADDER) out.damping = ladder * ks * p->loss;
  else if (p->scheme == SC_SID_TRACKING)
    out.damping = tracked > 0.0 ? v / tracked * ks * p->loss : 0.0;
  else out.damping = sign0(v) * sqrt(fabs(s->y * v)) * ks * p->loss;
  out.total = out.spring + out.damping;
  return out;
}

scSidForce sc_sid_relax_step(const scSidParams *p, scSidState *s, double x,
                             double v) {
  scSidForce out;
  double tangent;
  out.spring = sc_curve_eval_hint(&p->curve, x, &tangent, &s->c_table_hint);
  out.damping = sc_sid_damping_stiffness(p, x) * p->loss /
                SC_SID_VISCOUS_OMEGA * v;
  out.total = out.spring + out.damping;
  return out;
}
