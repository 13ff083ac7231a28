// Rigid-body modes of a model about its static equilibrium (`sidcar
// modes`, docs/modes.md): the simulator's step linearised by finite
// differences (sidcar/sim_linear.h), each SID channel as its complex
// stiffness k_s (1 + j tg phi) at the mode's frequency (an equivalent
// viscous c = k_s tg / omega, iterated to consistency), the eigenproblem
// by LAPACK (dgeev). For a chosen body: kinetic energy distribution
// (decoupling), torque roll axis, the mounts' elastic centre.
#ifndef SIDCAR_MODES_H
#define SIDCAR_MODES_H

#include <stdbool.h>

#include "sidcar/error.h"
#include "sidcar/model.h"
#include "sidcar/scenario.h"
#include "sidcar/sim.h"

enum { SC_MODES_MAX_LOCK = 32 };

typedef struct scModesOptions {
  scSimOptions sim;          ///< the run's options (dt, gravity, erp)
  int body;                  ///< model body whose motion is analysed
  int lock[SC_MODES_MAX_LOCK]; ///< joints locked besides engine cranks
  int nlock;
  bool lock_cranks;          ///< lock every sidcar:engine's crank joint
  bool isolate;              ///< hold every body outside the body's group
                             ///< (the powertrain on its mounts in a car)
  bool free_ok;              ///< count zero-frequency motions (a vehicle
                             ///< free on the road) instead of exit 2
  double max_hz;             ///< modes up to this f_undamped [Hz]; 0: all
  bool crank_axis_given;     ///< crank_axis set (else the engine's)
  double crank_axis[3];      ///< in the body's root-link frame [-]
  double eps;                ///< finite-difference step [m, rad, m/s, rad/s]
  double firing_hz;          ///< idle firing frequency [Hz]; 0: the engine's
  const scScenario *scenario; ///< its inputs at t = 0 hold in the settle
                             ///< and the linearisation (brakes, gear);
                             ///< NULL: the inputs' start values
} scModesOptions;

/// Defaults: sc_sim_default_options, body 0, cranks locked, eps 1e-6.
scModesOptions sc_modes_default_options(void);

typedef struct scMode {
  double f_undamped;  ///< [Hz], |mu| with every SID loss 0
  double f_damped;    ///< [Hz], Im(mu) with the SID losses
  double zeta;        ///< damping ratio -Re(mu) / |mu| [-]
  double omega_ref;   ///< the frequency the SID channels' c were taken at
                      ///< [rad/s] (= 2 pi f_damped at convergence)
  int iterations;     ///< of the consistency iteration
  double shape[6];    ///< the body's COM displacement [m] and rotation
                      ///< [rad], world axes, largest component 1
  double ked[6];      ///< kinetic energy shares x y z rx ry rz [-], the
                      ///< body's axes at the group's COM
  double *body_shape; ///< nmoving x 6, every moving body (same scale)
} scMode;

typedef struct scModesResult {
  int nmoving;           ///< moving bodies (of the model's)
  int *moving_body;      ///< nmoving model body indices
  int nmode;
  scMode *mode;          ///< nmode, by f_undamped
  int ngroup;            ///< bodies moving with the body through joints
  double mass;           ///< the group's [kg]
  double com[3];         ///< its centre of mass, world [m]
  double inertia[9];     ///< about com, world axes [kg m^2]
  double body_rot[9];    ///< the body's axes in world (columns)
  bool has_tra;          ///< a crank axis is known
  double crank_axis[3];  ///< world [-]
  double tra[3];         ///< I^-1 e_crank, unit, world [-]
  double tra_angle_deg;  ///< between tra and crank_axis [deg]
  bool has_elastic;      ///< bushings hold the group
  double elastic_centre[3]; ///< world [m]
  double elastic_axis[3];   ///< rotation under a static torque about the
                            ///< crank axis (or tra), unit, world [-]
  double elastic_tra_angle_deg; ///< between tra and elastic_axis [deg]
  double elastic_tra_distance;  ///< elastic centre to the TRA line [m]
  double firing_hz;      ///< idle firing frequency [Hz], 0 if none
  int physical;          ///< eigenvalues taken as the model's (2 a mode)
  int constraint;        ///< eigenvalues of the constraints' correction
  int zero;              ///< of zero frequency (with free_ok)
  int above;             ///< modes above max_hz, not listed
  double settle_s;       ///< the static settle's simulated time [s]
  int nlink;
  scPose *link_pose;     ///< nlink: every link's world pose, settled
  double *body_com;      ///< nmoving x 3: each moving body's centre of
                         ///< mass, settled, world [m]
} scModesResult;

/// Settles m (its SID parameters are changed meanwhile and put back) and
/// computes the modes. Returns 0, or 1 (no equilibrium, a step failed:
/// the run's failure) or 2 (the model cannot give modes: a free mechanism,
/// a joint to lock that cannot be), with the message in err.
int sc_modes_compute(scModel *m, const scModesOptions *o, scModesResult *r,
                     scError *err);

void sc_modes_result_free(scModesResult *r);

#endif
