// The engine on plain ODE bodies (sidcar/ode_engine.h): reads the crank
// angle and speed relative to the block, asks the engine layer (engine.h)
// for the cylinder pressures and torques, and applies them: each
// cylinder's gas force on its piston along the bore, away from the head,
// with the reaction on the block on the same line (the cylinder head);
// starter and friction torques on the crank with their reactions on the
// block; a dyno load on the crank reacted by the ground.
#include <math.h>
#include <string.h>

#include "sidcar/ode_engine.h"

static bool engine_init(scOdeEngine *e, const scEngineParams *params,
                        dJointID crank, const dJointID bore[], bool sliders,
                        scError *err) {
  memset(e, 0, sizeof *e);
  const char *why = "";
  if (!params) {
    sc_error_set(err, "engine: params are NULL");
    return false;
  }
  if (!sc_engine_init(&e->eng, params, &why)) {
    sc_error_set(err, "engine: %s", why);
    return false;
  }
  if (!crank || dJointGetType(crank) != dJointTypeHinge) {
    sc_error_set(err, "engine: the crank joint is not a hinge");
    return false;
  }
  e->crank = crank;
  e->crank_body = dJointGetBody(crank, 0);
  e->block_body = dJointGetBody(crank, 1);
  if (!e->crank_body) {
    sc_error_set(err, "engine: the crank hinge has no body 1 (the "
                      "crankshaft)");
    return false;
  }
  if (sliders && !bore && e->eng.p.ncyl > 0) {
    sc_error_set(err, "engine: no piston sliders given");
    return false;
  }
  for (int c = 0; sliders && c < e->eng.p.ncyl; ++c) {
    dJointID j = bore[c];
    if (!j || dJointGetType(j) != dJointTypeSlider) {
      sc_error_set(err, "engine: cylinder %d: its joint is not a slider",
                   c + 1);
      return false;
    }
    e->bore[c] = j;
    e->piston[c] = dJointGetBody(j, 0);
    if (!e->piston[c] || e->piston[c] == e->crank_body ||
        e->piston[c] == e->block_body) {
      sc_error_set(err, "engine: cylinder %d: the slider's body 1 must be "
                        "its piston (not 0, the crank or the block)", c + 1);
      return false;
    }
    if (dJointGetBody(j, 1) != e->block_body) {
      sc_error_set(err, "engine: cylinder %d: the slider's body 2 is not "
                        "the block (the crank hinge's body 2)", c + 1);
      return false;
    }
  }
  sc_engine_state_reset(&e->st);
  e->in.governor = 1.0;
  e->info.first_firing_t = -1.0;
  e->raw_last = dJointGetHingeAngle(e->crank);
  return true;
}

bool sc_ode_engine_init(scOdeEngine *e, const scEngineParams *params,
                        dJointID crank, const dJointID bore[],
                        scError *err) {
  return engine_init(e, params, crank, bore, true, err);
}

bool sc_ode_engine_init_crank(scOdeEngine *e, const scEngineParams *params,
                              dJointID crank, scError *err) {
  return engine_init(e, params, crank, NULL, false, err);
}

void sc_ode_engine_hold(scOdeEngine *e, bool hold) {
  if (hold) {
    e->raw_last = dJointGetHingeAngle(e->crank);
    dJointSetHingeParam(e->crank, dParamVel, 0.0);
    dJointSetHingeParam(e->crank, dParamFMax, 1e4);
    e->have_last = false; // nothing is applied while held
  } else if (e->holding) {
    dJointSetHingeParam(e->crank, dParamFMax, 0.0);
  }
  e->holding = hold;
}

static void engine_read(scOdeEngine *e, double *theta, double *omega) {
  double raw = dJointGetHingeAngle(e->crank);
  double d = raw - e->raw_last;
  d -= 2.0 * M_PI * floor((d + M_PI) / (2.0 * M_PI));
  e->raw_last = raw;
  *theta = e->info.theta + d;
  *omega = dJointGetHingeAngleRate(e->crank);
}

void sc_ode_engine_apply(scOdeEngine *e, double dt, double time) {
  // Held (a static settle): the engine is at rest and applies nothing;
  // the crank is held by its static friction, the hinge motor set by
  // sc_ode_engine_hold (the mechanism may sit at a dead centre, an
  // unstable equilibrium under gravity). The angle is followed.
  if (e->holding) {
    e->raw_last = dJointGetHingeAngle(e->crank);
    return;
  }
  double theta, omega;
  engine_read(e, &theta, &omega);
  // Work of what was applied over the last step: force x displacement.
  // (The pressures are taken at the step's start angle, as ODE's
  // semi-implicit Euler wants its forces at the start positions: the
  // motoring energy then balances with the gas springs' potential to 0.1%;
  // mid-step angles were tried and lost 2%.)
  if (e->have_last) {
    double dth = theta - e->theta_applied;
    e->info.starter_work += e->crank_torque_applied[0] * dth;
    e->info.friction_work += e->crank_torque_applied[1] * dth;
    e->info.dyno_work += e->crank_torque_applied[2] * dth;
    for (int c = 0; c < e->eng.p.ncyl && e->bore[c]; ++c) {
      double x = dJointGetSliderPosition(e->bore[c]);
      // the gas pushes the piston towards the crank (-axis)
      e->info.gas_work += -e->info.out.force[c] * (x - e->slider_applied[c]);
    }
  }
  e->info.theta = theta;
  e->info.omega = omega;
  long fired_before = e->st.firings;
  sc_engine_update(&e->eng, &e->st, &e->in, theta, omega, dt, &e->info.out);
  if (e->st.firings > fired_before && e->info.first_firing_t < 0)
    e->info.first_firing_t = time;
  e->info.firings = e->st.firings;
  const scEngineOutputs *o = &e->info.out;
  // Gas forces: on the piston along -axis (the joint axis points from the
  // crank to the head), on the block along +axis through the piston's
  // centre, so the pair has no moment.
  for (int c = 0; c < e->eng.p.ncyl && e->bore[c]; ++c) {
    dVector3 a;
    dJointGetSliderAxis(e->bore[c], a);
    const dReal *pos = dBodyGetPosition(e->piston[c]);
    double f = o->force[c];
    dBodyAddForce(e->piston[c], -f * a[0], -f * a[1], -f * a[2]);
    if (e->block_body)
      dBodyAddForceAtPos(e->block_body, f * a[0], f * a[1], f * a[2], pos[0],
                         pos[1], pos[2]);
    e->slider_applied[c] = dJointGetSliderPosition(e->bore[c]);
  }
  double dyno = 0.0;
  if (e->dyno != 0.0) dyno = -e->dyno * tanh(omega / 2.0);
  e->info.dyno_torque = dyno;
  dVector3 ax;
  dJointGetHingeAxis(e->crank, ax);
  double internal = o->starter_torque + o->friction_torque;
  double tc = internal + dyno;
  dBodyAddTorque(e->crank_body, tc * ax[0], tc * ax[1], tc * ax[2]);
  if (e->block_body)
    dBodyAddTorque(e->block_body, -internal * ax[0], -internal * ax[1],
                   -internal * ax[2]);
  e->crank_torque_applied[0] = o->starter_torque;
  e->crank_torque_applied[1] = o->friction_torque;
  e->crank_torque_applied[2] = dyno;
  e->theta_applied = theta;
  e->have_last = true;
}
