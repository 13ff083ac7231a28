// Internal to the simulation layer: the run data (struct scSim) of the
// floor every kind stands on: the model's bodies and joints in ODE, the
// force registry, the input vector, the probes and the kinds' data. A
// kind's own data lives in its file (src/sim/<kind>.c), reached through
// sc_sim_kind_data; sim.c iterates the kind table (kinds.c) and knows no
// kind's details. Helpers every kind may use: sidcar/sim_kind.h (world.c).
#ifndef SIDCAR_SIM_INTERNAL_H
#define SIDCAR_SIM_INTERNAL_H

#include "sidcar/sim.h"
#include "sidcar/sim_kind.h"

// A recorded scalar that is not a force-element channel (engine speed,
// cylinder pressure, ...): its column name with unit and where it lives.
typedef struct Probe {
  char name[128];
  const double *src;
} Probe;

// One slot of the input vector: its definition (names copied).
typedef struct InputSlot {
  scSimInputDef def;
  char name[128], alias[128], unit[32];
} InputSlot;

// A kind of this run and what its build returned.
typedef struct KindData {
  const scSimKind *kind;
  void *data;
  bool built; // build was called (destroy is then due)
} KindData;

typedef struct scsProjection scsProjection;

struct scSim {
  const scModel *model;
  scSimOptions opt;
  dWorldID world;
  dJointGroupID joints;
  dBodyID *body;            // nbody; 0 for the world body
  scPose *link_in_body;     // nlink: link frame in its ODE body frame
  scPose *link_zero;        // nlink: world pose at the zero configuration
  dJointID *joint_id;       // njoint; 0 for fixed/floating/driven joints
  double (*com_shift)[3];   // nbody: the ODE body's COM from the model
                            // body's, root-link axes: a reduced engine's
                            // block carries its parts' mass; else 0
  scForceRegistry *forces;
  KindData *kind;           // nkind, in table order
  int nkind;
  // The input vector: value[i] of slot[i] (sidcar/sim.h).
  double *input;
  InputSlot *input_slot;
  int ninput, input_cap;
  double (*vel_prev)[3];    // nbody x opt.accel_steps: the velocities of
                            // the last accel_steps steps, a ring indexed
                            // by the step count
  double (*acc)[3];         // nbody
  double (*step_bound)[2];  // nbody: the largest |F|^2 [N^2] and |T|^2
                            // [(N m)^2] one step may take (check_forces)
  double (*ext_torque)[3];  // nbody: external torque [N m] for the next
                            // step (or the whole of a settle)
  Probe *probe;
  int nprobe, probe_cap;
  bool settling;            // inside sc_sim_settle's relaxation
  scSettleMonitor settle_monitor;
  void *settle_user;
  double settle_s, settle_residual; // the last settle's time and speed
  double settle_force; // its last step's largest net force / weight [-]
  double time;
  long steps;
  scSimProfile *prof;       // NULL unless the caller times the steps
  scsProjection *projection; // NULL unless a loop is projected
};

// Value of input `id` now (ids come from sc_sim_add_input).
static inline double scs_input(const scSim *s, int id) { return s->input[id]; }

// A kind's array of n zeroed elements of `size` bytes, also put in *data
// (its hooks' data); NULL with "out of memory" in err.
void *scs_kind_array(void **data, int n, size_t size, scError *err);
// A kind's destroy hook when its data is one allocation.
void scs_kind_free(scSim *s, void *data);

// True for a registry index >= 0; else "out of memory" in err.
bool scs_registered(int registry_index, scError *err);

// The model body's own COM position and velocity (the ODE body's, less
// its com_shift): what the recorder and the accelerations report.
void scs_body_com(const scSim *s, int b, double pos[3], double vel[3]);
// Sets body b moving by the screw (w [rad/s], v0 [m/s] the velocity of
// the point at the world origin), its acceleration history as if it had
// moved so for ever (sc_sim_spin, sc_sim_roll).
void scs_set_body_motion(scSim *s, int b, const double w[3],
                         const double v0[3]);

scPose scs_pose_from_ode(dBodyID b);
void scs_pose_to_ode(const scPose *p, dBodyID b);
// World pose of a link now.
scPose scs_link_world(const scSim *s, int link);
// World pose of body b's frame (at its COM) at the zero configuration.
scPose scs_body_zero_pose(const scSim *s, int b);
// World axis line of a revolute/continuous joint now: a point and the unit
// axis (the zero configuration's for a driven joint).
void scs_joint_line(const scSim *s, int joint, double p[3], double a[3]);

// structure.c: the ODE bodies, joints and loop joints of the model.
bool scs_build_structure(scSim *s, scError *err);

// loop_projection.c: sidcar:loop project="true", after each dWorldStep
// (its file says how). Build: false with "out of memory"; step: false
// when out of memory.
bool scs_projection_build(scSim *s, scError *err);
bool scs_projection_step(scSim *s);
void scs_projection_free(scsProjection *p);

// Kinds other kinds ask about (the kind files).
extern const scSimKind sc_kind_gear, sc_kind_clutch, sc_kind_collision;
// True when gear mesh g is engaged now (always, without `select`).
bool scs_gear_engaged(const scSim *s, int g);
// The model body both axes of mesh g are fixed in.
int scs_gear_housing(const scSim *s, int g);
// True when clutch i has a capacity > 0 now (sc_sim_spin passes a start
// rate across it).
bool scs_clutch_engaged(const scSim *s, int i);
/// The ODE clutch of sidcar:clutch i (reduced rotors read its capacity
/// and write its state: rotors.c).
scOdeClutch *scs_clutch_ode(scSim *s, int i);
/// Sets gear g's recorded mesh torque [N m] (reduced rotors: rotors.c).
void scs_gear_set_torque(scSim *s, int g, double torque);
/// Gear g's ODE transmission joint.
dJointID scs_gear_joint(const scSim *s, int g);
/// Where gear g's engagement lives (it changes with the input `gear`).
const bool *scs_gear_engaged_flag(const scSim *s, int g);
/// Where a reduced sidcar:engine keeps the J(theta) [kg m^2] it adds to
/// its crank's axial inertia each step; NULL: no reduced engine on that
/// crank joint.
const double *scs_engine_crank_added_inertia(const scSim *s,
                                            int crank_joint);
// The road geoms tires collide with (contact.c): the static space.
dSpaceID scs_collision_road(const scSim *s);
// tire.c: tire i's contact point of the last step, its rolling direction
// (the law's l: axle x road normal, unit) and the road normal, world;
// false when it carries no load.
bool scs_tire_contact(const scSim *s, int i, double contact[3],
                      double forward[3], double normal[3]);

// Every kind's restart hook (sc_sim_spin set the velocities).
void scs_restart_kinds(scSim *s);

// kinds.c: the table, built-ins first.
int scs_kind_table(const scSimKind *const **table);

// The sim's whole state in memory (state.c): the bodies and every kind's
// save hook, for the settle to step back to (sim.c). NULL when out of
// memory; free() it. Restore: false with err when the bytes do not fit.
unsigned char *scs_snapshot_take(const scSim *s, size_t *size);
bool scs_snapshot_restore(scSim *s, const unsigned char *snap, size_t size,
                          scError *err);
// Every kind's run state (what --save-state writes of them) into memory
// (free() it; NULL when out of memory, *n its bytes), and back into the
// same sim (false if a kind refuses it): the linearisation restarts each
// step from it (src/sim/linearise.c).
unsigned char *scs_kinds_snapshot(const scSim *s, size_t *n);
bool scs_kinds_put_back(scSim *s, const unsigned char *buf, size_t n);

#endif
