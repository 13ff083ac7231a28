// sc_run: settle, roll and spin, step, record, watch (sidcar/run.h).
#include "sidcar/run.h"

#include <math.h>
#include <string.h>
#include <time.h>

#include "sim_internal.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void sc_run_defaults(const scScenario *sc, scSimOptions *so,
                     scRunOptions *ro) {
  memset(ro, 0, sizeof *ro);
  ro->duration_s = sc && sc->duration > 0.0 ? sc->duration : 1.0;
  ro->record_every = 10;
  ro->settle = true;
  if (sc && sc->has_initial_speed) {
    ro->roll = true;
    ro->roll_speed = sc->initial_speed;
  }
  so->dt = sc && sc->dt > 0.0 ? sc->dt : 1e-4;
  if (sc && sc->erp > 0.0) so->erp = sc->erp;
  if (sc && sc->has_slope) {
    so->ground = true;
    so->slope_rad = atan(sc->slope_pct / 100.0);
  }
}

void sc_run_couple(scSimOptions *so, const scRunOptions *ro) {
  so->accel_steps = ro->record_every > 10000 ? 10000 : (int)ro->record_every;
  if (so->accel_steps < 1) so->accel_steps = 1;
}

static void progress(const scRunOptions *o, bool settling, double sim_s,
                     double wall_s, double speed, bool done) {
  if (!o->progress) return;
  scRunProgress p = {settling, sim_s, o->duration_s, wall_s, speed, done};
  o->progress(o->user, &p);
}

// The settle's reports, at most one every progress_every_s of wall time.
typedef struct SettleWatch {
  const scRunOptions *o;
  double t0, next, every;
} SettleWatch;

static bool cancelled(const scRunOptions *o) { return o->cancel && *o->cancel; }

static bool settle_report(void *user, double settle_s, double speed) {
  SettleWatch *w = user;
  if (cancelled(w->o)) return false;
  if (!w->o->progress) return true;
  double wall = now_s() - w->t0;
  if (wall < w->next) return true;
  w->next = wall + w->every;
  progress(w->o, true, settle_s, wall, speed, false);
  return true;
}

static bool row(const scRunOptions *o, scSim *s, long *rows, scError *err) {
  if (!o->row) return true;
  ++*rows;
  double t0 = s->prof ? now_s() : 0.0;
  bool ok = o->row(o->user, s, err);
  if (s->prof) s->prof->record += now_s() - t0;
  return ok;
}

static long run_steps(const scRunOptions *o, double dt_s) {
  return (long)llround(o->duration_s / dt_s);
}

long sc_run_rows(const scRunOptions *o, double dt_s) {
  if (!(o->duration_s > 0.0) || o->record_every < 1 || !(dt_s > 0.0))
    return 0;
  return 1 + run_steps(o, dt_s) / o->record_every;
}

bool sc_run(scSim *s, const scRunOptions *o, scRunResult *r) {
  memset(r, 0, sizeof *r);
  r->status = SC_RUN_FAILED;
  if (!(o->duration_s > 0.0) || o->record_every < 1) {
    sc_error_set(&r->error, "run: duration must be > 0 and record_every "
                            ">= 1");
    return false;
  }
  double t0 = now_s();
  double every = o->progress_every_s > 0.0 ? o->progress_every_s : 0.5;
  if (o->inputs && !o->from_state) sc_sim_inputs_apply(o->inputs, s, 0.0);
  if (o->settle && !o->from_state) {
    SettleWatch watch = {o, t0, every, every};
    if (o->progress || o->cancel)
      sc_sim_set_settle_monitor(s, settle_report, &watch);
    bool settled = sc_sim_settle(s, &r->error);
    sc_sim_set_settle_monitor(s, NULL, NULL);
    r->settle_wall_s = now_s() - t0;
    sc_sim_settle_result(s, &r->settle_s, &r->settle_speed);
    progress(o, true, r->settle_s, r->settle_wall_s, r->settle_speed, true);
    if (!settled) {
      r->status = cancelled(o) ? SC_RUN_INTERRUPTED : SC_RUN_SETTLE_FAILED;
      return false;
    }
  }
  if (o->settled && !o->settled(o->user, s, &r->error)) return false;
  if (s->prof) memset(s->prof, 0, sizeof *s->prof); // the run's steps only
  double t1 = now_s();
  if (o->roll && !sc_sim_roll(s, o->roll_speed, &r->error)) return false;
  if (o->inputs && !sc_sim_inputs_spin(o->inputs, s, &r->error)) return false;
  if (!row(o, s, &r->rows, &r->error)) return false;
  if (o->step && !o->step(o->user, s, &r->error)) return false;
  long steps = run_steps(o, s->opt.dt);
  double next_progress = every;
  for (long i = 1; i <= steps; ++i) {
    if (o->inputs) sc_sim_inputs_apply(o->inputs, s, sc_sim_time(s));
    if (!sc_sim_step(s, &r->error)) {
      r->status = SC_RUN_DIVERGED;
      break;
    }
    r->steps = i;
    if (i % o->record_every == 0 && !row(o, s, &r->rows, &r->error)) {
      r->run_wall_s = now_s() - t1;
      return false;
    }
    if (o->step && !o->step(o->user, s, &r->error)) {
      r->run_wall_s = now_s() - t1;
      return false;
    }
    if (cancelled(o)) {
      r->status = SC_RUN_INTERRUPTED;
      sc_error_set(&r->error, "interrupted at t = %.6g s", sc_sim_time(s));
      break;
    }
    if (o->progress && (i & 255) == 0) {
      double wall = now_s() - t1;
      if (wall >= next_progress) {
        progress(o, false, sc_sim_time(s), wall, 0.0, false);
        next_progress = wall + every;
      }
    }
  }
  r->run_wall_s = now_s() - t1;
  progress(o, false, sc_sim_time(s), r->run_wall_s, 0.0, true);
  if (r->status == SC_RUN_DIVERGED || r->status == SC_RUN_INTERRUPTED)
    return false;
  r->status = SC_RUN_OK;
  return true;
}
