// Vehicle probes: for a free root body (no `world` root) with tires, its
// speed along its forward x axis, its acceleration in its own axes (the
// velocity change over the last scSimOptions.accel_steps steps, gravity not
// included), its pitch and yaw rate.
#include <math.h>
#include <stdlib.h>

#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct VehicleProbes {
  dBodyID body;
  int b;            // model body index
  double speed;     // [m/s] COM velocity along the body's x axis
  double accel[3];  // [m/s^2] in the body's axes
  double pitch;     // [rad] about the body's y axis from level, + nose down
  double yaw_rate;  // [rad/s] about the body's z axis, + to the left
} VehicleProbes;

static void update(scSim *s, void *data) {
  VehicleProbes *v = data;
  if (!v) return;
  const dReal *R = dBodyGetRotation(v->body); // row-major 3x4
  const dReal *vel = dBodyGetLinearVel(v->body);
  const double *a = s->acc[v->b]; // world, over the last accel_steps
  v->speed = 0.0;
  for (int i = 0; i < 3; ++i) {
    v->speed += (double)R[4 * i + 0] * (double)vel[i];
    v->accel[i] = 0.0;
    for (int k = 0; k < 3; ++k) v->accel[i] += (double)R[4 * k + i] * a[k];
  }
  const dReal *w = dBodyGetAngularVel(v->body);
  v->yaw_rate = (double)R[2] * w[0] + (double)R[6] * w[1] + (double)R[10] * w[2];
  // ZYX Euler pitch: the forward axis' world z is -sin(pitch).
  double fx = R[0], fy = R[4], fz = R[8];
  v->pitch = atan2(-fz, sqrt(fx * fx + fy * fy));
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  if (sc_model_root_is_world(m) || m->ntire == 0 || m->nlink == 0)
    return true;
  int b = m->link[0].body;
  if (!s->body[b]) return true;
  VehicleProbes *v = sc_calloc(1, sizeof *v);
  *data = v;
  if (!v) {
    sc_error_set(err, "out of memory");
    return false;
  }
  v->body = s->body[b];
  v->b = b;
  if (!sc_sim_add_probe(s, "vehicle.speed[m/s]", &v->speed, err) ||
      !sc_sim_add_probe(s, "vehicle.accel_x[m/s^2]", &v->accel[0], err) ||
      !sc_sim_add_probe(s, "vehicle.accel_y[m/s^2]", &v->accel[1], err) ||
      !sc_sim_add_probe(s, "vehicle.accel_z[m/s^2]", &v->accel[2], err) ||
      !sc_sim_add_probe(s, "vehicle.pitch[rad]", &v->pitch, err) ||
      !sc_sim_add_probe(s, "vehicle.yaw_rate[rad/s]", &v->yaw_rate, err))
    return false;
  update(s, v);
  return true;
}

// After each step (the accelerations are the core's, computed before the
// kinds' after-step work) and once the model is at rest.
// The run state (sidcar/sim_state.h): the recorded values (none without a
// vehicle body).
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  (void)s;
  VehicleProbes *v = data;
  if (!v) return;
  SC_STATE_PUT(w, v->speed);
  SC_STATE_PUT(w, v->accel);
  SC_STATE_PUT(w, v->pitch);
  SC_STATE_PUT(w, v->yaw_rate);
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  (void)s;
  VehicleProbes *v = data;
  if (!v) return true;
  return SC_STATE_GET(r, v->speed) && SC_STATE_GET(r, v->accel) &&
         SC_STATE_GET(r, v->pitch) && SC_STATE_GET(r, v->yaw_rate);
}

const scSimKind sc_kind_vehicle = {.name = "vehicle", .build = build,
                                   .after = update, .settled = update,
                                   .restart = update,
                                   .destroy = scs_kind_free,
    .save = save_state, .load = load_state};
