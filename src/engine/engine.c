// The engine layer (engine.h): slider-crank, cylinder pressure, friction,
// starter, idle governor. libm only.
#include "sidcar/engine.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

scEngineParams sc_engine_default(void) {
  scEngineParams p;
  memset(&p, 0, sizeof p);
  p.ncyl = 4;
  p.firing_order[0] = 1;
  p.firing_order[1] = 3;
  p.firing_order[2] = 4;
  p.firing_order[3] = 2;
  p.bore = 0.0765;
  p.stroke = 0.0756;
  p.conrod = 0.136;
  p.compression_ratio = 10.5;
  p.poly_n = 1.3;
  p.p_ambient = 1.013e5;
  p.p_exhaust = 1.05e5;
  p.p_manifold_idle = 0.35e5;
  p.t_manifold = 310.0;
  p.vol_eff = 0.85;
  p.afr = 14.7;
  p.lhv = 43.0e6;
  p.comb_eff = 0.95;
  p.wiebe_start = -10.0 * M_PI / 180.0;
  p.wiebe_duration = 50.0 * M_PI / 180.0;
  p.wiebe_a = 5.0;
  p.wiebe_m = 2.0;
  p.firing_speed = 150.0 * M_PI / 30.0;
  p.fmep0 = 0.97e5;
  p.fmep1 = 0.15e5;
  p.fmep2 = 0.05e5;
  p.friction_smooth = 2.0;
  p.starter_stall = 11.0;
  p.starter_free_speed = 3000.0 * M_PI / 30.0;
  p.starter_ratio = 12.0;
  p.idle_speed = 800.0 * M_PI / 30.0;
  p.gov_kp = 0.03;
  p.gov_ki = 0.3;
  p.gov_fuel_max = 1.0;
  return p;
}

static double wrap(double a, double period) {
  a = fmod(a, period);
  if (a < 0) a += period;
  return a;
}

double sc_engine_volume(const scEngine *e, double alpha) {
  double s;
  sc_engine_piston(e, alpha, &s, NULL);
  return e->v_clear + e->area * s;
}

void sc_engine_piston(const scEngine *e, double alpha, double *s,
                      double *ds_dalpha) {
  double r = e->r, l = e->p.conrod;
  double sn = sin(alpha), cs = cos(alpha);
  double root = sqrt(l * l - r * r * sn * sn);
  if (s) *s = r * (1.0 - cs) + l - root;
  if (ds_dalpha) *ds_dalpha = r * sn + r * r * sn * cs / root;
}

static double wiebe_xb(const scEngineParams *p, double phi) {
  double u = (phi - p->wiebe_start) / p->wiebe_duration;
  if (u <= 0.0) return 0.0;
  return 1.0 - exp(-p->wiebe_a * pow(u, p->wiebe_m + 1.0));
}

bool sc_engine_init(scEngine *e, const scEngineParams *p, const char **why) {
  static const char *msg = "";
  *why = msg;
  memset(e, 0, sizeof *e);
  if (p->ncyl < 1 || p->ncyl > SC_ENGINE_MAX_CYL) {
    *why = "cylinders must be 1..8";
    return false;
  }
  bool seen[SC_ENGINE_MAX_CYL] = {false};
  for (int k = 0; k < p->ncyl; ++k) {
    int c = p->firing_order[k];
    if (c < 1 || c > p->ncyl || seen[c - 1]) {
      *why = "firing_order must list each cylinder 1..ncyl once";
      return false;
    }
    seen[c - 1] = true;
  }
  const double pos[] = {p->bore,          p->stroke,      p->conrod,
                        p->poly_n,        p->p_ambient,   p->p_exhaust,
                        p->p_manifold_idle, p->t_manifold, p->afr,
                        p->lhv,           p->wiebe_duration, p->wiebe_a,
                        p->friction_smooth, p->starter_free_speed,
                        p->starter_ratio};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; ++i) {
    if (!(pos[i] > 0.0) || !isfinite(pos[i])) {
      *why = "bore, stroke, conrod, poly_n, pressures, t_manifold, afr, lhv, "
             "wiebe_duration, wiebe_a, friction_smooth, starter speed and "
             "ratio must be > 0 and finite";
      return false;
    }
  }
  const double nonneg[] = {p->vol_eff,     p->comb_eff,    p->wiebe_m,
                           p->firing_speed, p->fmep0,      p->fmep1,
                           p->fmep2,       p->starter_stall, p->idle_speed,
                           p->gov_kp,      p->gov_ki,      p->gov_fuel_max};
  for (size_t i = 0; i < sizeof nonneg / sizeof nonneg[0]; ++i) {
    if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i])) {
      *why = "efficiencies, Wiebe m, speeds, fmep terms, starter torque and "
             "governor gains must be >= 0 and finite";
      return false;
    }
  }
  if (!(p->compression_ratio > 1.0) || !isfinite(p->compression_ratio)) {
    *why = "compression_ratio must be > 1";
    return false;
  }
  if (!(p->conrod > p->stroke / 2.0)) {
    *why = "conrod must be longer than the crank radius (stroke / 2)";
    return false;
  }
  if (!isfinite(p->wiebe_start) || p->wiebe_start < -M_PI ||
      p->wiebe_start + p->wiebe_duration > M_PI) {
    *why = "combustion (wiebe_start .. + wiebe_duration) must lie in the "
           "closed phase, -pi .. pi";
    return false;
  }
  if (p->comb_eff > 1.0 || p->vol_eff > 2.0 || p->gov_fuel_max > 1.0) {
    *why = "comb_eff and gov_fuel_max must be <= 1, vol_eff <= 2";
    return false;
  }
  e->p = *p;
  e->area = M_PI / 4.0 * p->bore * p->bore;
  e->r = p->stroke / 2.0;
  e->lambda = e->r / p->conrod;
  e->v_disp = e->area * p->stroke;
  e->v_clear = e->v_disp / (p->compression_ratio - 1.0);
  for (int k = 0; k < p->ncyl; ++k) {
    int c = p->firing_order[k] - 1;
    e->fire_angle[c] = 4.0 * M_PI * k / p->ncyl;
    e->pin_angle[c] = -wrap(e->fire_angle[c], 2.0 * M_PI);
  }
  // Closed phase heat-release integral, 16 Simpson panels per interval.
  double n = p->poly_n, h = 2.0 * M_PI / (SC_ENGINE_TABLE - 1);
  e->g[0] = 0.0;
  for (int k = 1; k < SC_ENGINE_TABLE; ++k) {
    double a = -M_PI + (k - 1) * h, sum = 0.0;
    const int sub = 16;
    double hs = h / sub;
    for (int j = 0; j < sub; ++j) {
      double x0 = a + j * hs, x1 = x0 + 0.5 * hs, x2 = x0 + hs;
      double f[3], xs[3] = {x0, x1, x2};
      for (int q = 0; q < 3; ++q) {
        double d = 1e-6;
        double dxb = (wiebe_xb(p, xs[q] + d) - wiebe_xb(p, xs[q] - d)) /
                     (2.0 * d);
        f[q] = pow(sc_engine_volume(e, xs[q]), n - 1.0) * dxb;
      }
      sum += hs / 6.0 * (f[0] + 4.0 * f[1] + f[2]);
    }
    e->g[k] = e->g[k - 1] + sum;
  }
  return true;
}

double sc_engine_cyl_alpha(const scEngine *e, int cyl, double theta) {
  return theta + e->pin_angle[cyl];
}

double sc_engine_cyl_phase(const scEngine *e, int cyl, double theta) {
  return wrap(theta - e->fire_angle[cyl] + 2.0 * M_PI, 4.0 * M_PI) -
         2.0 * M_PI;
}

double sc_engine_manifold(const scEngine *e, double throttle) {
  double t = fmin(1.0, fmax(0.0, throttle));
  return e->p.p_manifold_idle + t * (e->p.p_ambient - e->p.p_manifold_idle);
}

double sc_engine_heat_full(const scEngine *e, double p_man) {
  double rho = p_man / (287.0 * e->p.t_manifold);
  double m_air = e->p.vol_eff * rho * e->v_disp;
  return e->p.comb_eff * e->p.lhv * m_air / e->p.afr;
}

double sc_engine_pressure(const scEngine *e, double phi, double p_man,
                          double q) {
  if (phi < -M_PI) return p_man;            // intake
  if (phi >= M_PI) return e->p.p_exhaust;   // exhaust
  double n = e->p.poly_n;
  double v = sc_engine_volume(e, phi);
  double v_bdc = e->v_clear + e->v_disp;
  double gval = 0.0;
  if (q > 0.0 && phi > e->p.wiebe_start) {
    double u = (phi + M_PI) / (2.0 * M_PI) * (SC_ENGINE_TABLE - 1);
    int k = (int)u;
    if (k >= SC_ENGINE_TABLE - 1) k = SC_ENGINE_TABLE - 2;
    double f = u - k;
    gval = e->g[k] + f * (e->g[k + 1] - e->g[k]);
  }
  return (p_man * pow(v_bdc, n) + (n - 1.0) * q * gval) / pow(v, n);
}

double sc_engine_friction(const scEngine *e, double omega) {
  double krpm = fabs(omega) * 30.0 / M_PI / 1000.0;
  double fmep = e->p.fmep0 + e->p.fmep1 * krpm + e->p.fmep2 * krpm * krpm;
  double t = fmep * e->v_disp * e->p.ncyl / (4.0 * M_PI);
  return -t * tanh(omega / e->p.friction_smooth);
}

double sc_engine_starter(const scEngine *e, bool engaged, double omega) {
  if (!engaged) return 0.0;
  double pinion = omega * e->p.starter_ratio;
  if (pinion >= e->p.starter_free_speed) return 0.0; // freewheel
  double tm = e->p.starter_stall * (1.0 - pinion / e->p.starter_free_speed);
  if (tm > e->p.starter_stall) tm = e->p.starter_stall; // turning backwards
  return tm * e->p.starter_ratio;
}

double sc_engine_gas_torque(const scEngine *e, double p, double alpha) {
  double ds;
  sc_engine_piston(e, alpha, NULL, &ds);
  return (p - e->p.p_ambient) * e->area * ds;
}

void sc_engine_state_reset(scEngineState *st) { memset(st, 0, sizeof *st); }

void sc_engine_update(const scEngine *e, scEngineState *st,
                      const scEngineInputs *in, double theta, double omega,
                      double dt, scEngineOutputs *out) {
  const scEngineParams *p = &e->p;
  // Fuel: the governor's PI on the speed error, or the command.
  double fuel = fmin(1.0, fmax(0.0, in->fuel_cmd));
  if (in->governor > 0.5) {
    double err = p->idle_speed - omega;
    double u = p->gov_kp * err + st->gov_int;
    if (u > 0.0 && u < p->gov_fuel_max) st->gov_int += p->gov_ki * err * dt;
    else if ((u <= 0.0 && err > 0.0) || (u >= p->gov_fuel_max && err < 0.0))
      st->gov_int += p->gov_ki * err * dt; // anti-windup: only back inside
    u = p->gov_kp * err + st->gov_int;
    fuel = fmin(p->gov_fuel_max, fmax(0.0, u));
  }
  if (!in->fuel) fuel = 0.0;
  st->fuel = fuel;
  double p_man = sc_engine_manifold(e, in->throttle);
  out->p_manifold = p_man;
  out->fuel = fuel;
  out->gas_torque = 0.0;
  bool can_fire = in->fuel && fuel > 0.0 && omega >= p->firing_speed;
  for (int c = 0; c < p->ncyl; ++c) {
    double phi = sc_engine_cyl_phase(e, c, theta);
    if (st->started) {
      double prev = st->phase_prev[c];
      // Spark: the cycle angle crosses the start of combustion forwards.
      if (prev < p->wiebe_start && phi >= p->wiebe_start &&
          phi - prev < M_PI) {
        st->q[c] = can_fire ? fuel * sc_engine_heat_full(e, p_man) : 0.0;
        if (st->q[c] > 0.0) {
          if (!st->fired) st->first_firing_theta = theta;
          st->fired = true;
          st->firings++;
        }
      }
      // The cycle ends at exhaust valve opening (or runs backwards out of
      // the closed phase): no heat carried into the next one.
      if (phi < -M_PI || phi >= M_PI) st->q[c] = 0.0;
    }
    st->phase_prev[c] = phi;
    out->p[c] = sc_engine_pressure(e, phi, p_man, st->q[c]);
    out->force[c] = (out->p[c] - p->p_ambient) * e->area;
    out->gas_torque += sc_engine_gas_torque(e, out->p[c],
                                            sc_engine_cyl_alpha(e, c, theta));
  }
  st->started = true;
  out->starter_torque = sc_engine_starter(e, in->starter, omega);
  out->friction_torque = sc_engine_friction(e, omega);
}
