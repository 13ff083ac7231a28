// vehicles/mount_rig.urdf: a 150 kg powertrain on three SID mounts.
// At static equilibrium the mounts carry the weight; the run starts at
// rest; SID states stay bounded through a long shaken run.
#include <stdio.h>

#include "sidcar/pose.h"
#include "sidcar/sim.h"
#include "../test.h"

static const char *kRig = SIDCAR_SOURCE_DIR "/vehicles/mount_rig.urdf";

static scSim *make_sim(scModel **m) {
  scError err = {{0}};
  *m = sc_model_load_urdf(kRig, NULL, &err);
  if (!*m) {
    fprintf(stderr, "%s\n", err.message);
    return NULL;
  }
  scSimOptions o = sc_sim_default_options();
  scSim *s = sc_sim_create(*m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static double block_mass(const scModel *m) {
  return m->link[sc_model_link_index(m, "block")].mass;
}

// Sum of the vertical forces of the mounts on the block [N].
static double mount_lift(const scSim *s, const scModel *m) {
  double fz = 0.0;
  for (int i = 0; i < m->nbushing; ++i) fz += sc_sim_bushing(s, i)->force_world[2];
  return fz;
}

static void test_static_equilibrium_carries_the_weight(void) {
  scModel *m;
  scSim *s = make_sim(&m);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_settle(s, &err));
  double weight = block_mass(m) * 9.81;
  ENSURE_REL(mount_lift(s, m), weight, 1e-3);
  // From there the run starts at rest: no drop, no bounce.
  int b = m->link[sc_model_link_index(m, "block")].body;
  double p0[3], p1[3], v[3];
  sc_sim_body_motion(s, b, p0, NULL, NULL);
  for (int i = 0; i < 10000; ++i) ENSURE(sc_sim_step(s, &err));
  sc_sim_body_motion(s, b, p1, v, NULL);
  printf("  mounts lift %.3f N against the weight %.3f N; drift over 1 s "
         "%.2g m\n", mount_lift(s, m), weight, fabs(p1[2] - p0[2]));
  ENSURE(fabs(p1[2] - p0[2]) < 1e-6);
  ENSURE(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < 1e-5);
  ENSURE_REL(mount_lift(s, m), weight, 1e-3);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static double max_abs_y(const scSim *s, const scModel *m) {
  double y = 0.0;
  for (int i = 0; i < m->nbushing; ++i)
    for (int c = 0; c < 6; ++c)
      y = fmax(y, fabs(sc_sim_bushing(s, i)->state[c].y));
  return y;
}

// 60 s of shaking at 12 Hz: the strain integrals settle to a steady
// oscillation; the moving average keeps the preload out of them.
static void test_sid_states_bounded_over_60_s(void) {
  scModel *m;
  scSim *s = make_sim(&m);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_settle(s, &err));
  // The largest static deflection: without the moving average y would
  // settle at x_static / omega_1 (eq. 11 with a constant x).
  double x_static = 0.0;
  for (int i = 0; i < m->nbushing; ++i)
    for (int c = 0; c < 3; ++c)
      x_static = fmax(x_static, fabs(sc_sim_bushing(s, i)->channel[c].x));
  const double omega1 = m->bushing[0].channel[2].omega1;
  const double f = 12.0, amp = 5e-4, dt = 1e-4;
  int drive = sc_sim_input_id(s, "drive.shaker");
  ENSURE(drive >= 0);
  double y_mid = 0.0, y_end = 0.0;
  for (long i = 0; i < 600000; ++i) {
    double t = i * dt, w = 2.0 * M_PI * f;
    sc_sim_set_input(s, drive, amp * sin(w * t));
    sc_sim_set_input(s, drive + 1, amp * w * cos(w * t));
    ENSURE(sc_sim_step(s, &err));
    double y = max_abs_y(s, m);
    if (t >= 20.0 && t < 40.0) y_mid = fmax(y_mid, y);
    if (t >= 40.0) y_end = fmax(y_end, y);
  }
  printf("  max |y| 20-40 s: %.4g, 40-60 s: %.4g; x_static / omega_1 = "
         "%.4g\n", y_mid, y_end, x_static / omega1);
  ENSURE(isfinite(y_end) && y_end > 0.0);
  ENSURE(y_end <= 1.01 * y_mid);
  // The moving average keeps the static deflection out of y.
  ENSURE(x_static > 1e-3);
  ENSURE(y_end < 0.1 * x_static / omega1);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// Moment [N m] of all mount forces and torques on the block about its
// centre of mass, world axes.
static void mount_moment(const scSim *s, const scModel *m, int block_link,
                         double moment[3]) {
  double com[3];
  sc_sim_body_motion(s, m->link[block_link].body, com, NULL, NULL);
  moment[0] = moment[1] = moment[2] = 0.0;
  for (int i = 0; i < m->nbushing; ++i) {
    const scOdeBushing *b = sc_sim_bushing(s, i);
    dVector3 pb;
    dBodyGetRelPointPos(b->def.body2, b->def.pos2[0], b->def.pos2[1],
                        b->def.pos2[2], pb);
    double r[3] = {pb[0] - com[0], pb[1] - com[1], pb[2] - com[2]};
    const double *f = b->force_world;
    moment[0] += r[1] * f[2] - r[2] * f[1] + b->torque_world[0];
    moment[1] += r[2] * f[0] - r[0] * f[2] + b->torque_world[1];
    moment[2] += r[0] * f[1] - r[1] * f[0] + b->torque_world[2];
  }
}

// A constant 600 N m about the crank axis (the drive-torque reaction): once
// the motion has died away, the mounts' forces and torques balance it about
// the block's centre of mass (gravity acts there and adds no moment).
static void test_mounts_balance_a_drive_torque(void) {
  scModel *m;
  scSim *s = make_sim(&m);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_settle(s, &err));
  int l = sc_model_link_index(m, "block");
  const double torque = 600.0;
  for (int i = 0; i < 40000; ++i) { // 4 s: decays about 40 cycles
    scPose p = sc_sim_link_pose(s, l);
    double axis[3] = {0, 1, 0}, w[3];
    sc_quat_rotate(p.q, axis, w);
    for (int k = 0; k < 3; ++k) w[k] *= torque;
    sc_sim_add_link_torque(s, l, w);
    ENSURE(sc_sim_step(s, &err));
  }
  double moment[3];
  mount_moment(s, m, l, moment);
  scPose p = sc_sim_link_pose(s, l);
  double axis[3] = {0, 1, 0}, w[3];
  sc_quat_rotate(p.q, axis, w);
  printf("  mount moment about the COM (%.2f, %.2f, %.2f) N m against the "
         "applied %.0f N m about y\n", moment[0], moment[1], moment[2],
         torque);
  for (int k = 0; k < 3; ++k) ENSURE_NEAR(moment[k], -torque * w[k], 0.01 * torque);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// A torque added before sc_sim_settle is part of the static equilibrium:
// right after settling, the mounts already balance it.
static void test_settle_includes_a_torque_preload(void) {
  scModel *m;
  scSim *s = make_sim(&m);
  ENSURE(s);
  scError err = {{0}};
  int l = sc_model_link_index(m, "block");
  const double torque[3] = {0.0, 400.0, 0.0};
  sc_sim_add_link_torque(s, l, torque);
  ENSURE(sc_sim_settle(s, &err));
  double moment[3];
  mount_moment(s, m, l, moment);
  double my = moment[1];
  printf("  after settling under 400 N m: mount moment about y %.2f N m\n", my);
  ENSURE_NEAR(my, -400.0, 4.0);
  sc_sim_destroy(s);
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_static_equilibrium_carries_the_weight, filter);
  RUN_TEST(test_sid_states_bounded_over_60_s, filter);
  RUN_TEST(test_mounts_balance_a_drive_torque, filter);
  RUN_TEST(test_settle_includes_a_torque_preload, filter);
  TEST_MAIN_END();
}
