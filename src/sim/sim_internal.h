// Internal to the simulation layer: the run data (struct scSim) and the
// helpers that element builders share. One element kind a file (sim.c:
// bodies, joints, loops, SID elements, drives; more kinds add a builder
// here and one call in sc_sim_create).
#ifndef SIDCAR_SIM_INTERNAL_H
#define SIDCAR_SIM_INTERNAL_H

#include "sidcar/sim.h"
#include "sidcar/clutch.h"
#include "sidcar/ode_shaft.h"
#include "sidcar/tire.h"

typedef struct JointDamping {
  dJointID joint;
  bool slider;
  scSliderFrame slider_frame; // slider: position and exact rate
  double damping; // [N m s/rad or N s/m]
} JointDamping;

typedef struct Drive {
  int joint;          // model joint index
  dBodyID body;       // kinematic child body
  double position;    // prescribed [m or rad]
  double rate;        // [m/s or rad/s]
} Drive;

// A recorded scalar that is not a force-element channel (engine speed,
// cylinder pressure, ...): its column name with unit and where it lives.
typedef struct Probe {
  char name[128];
  const double *src;
} Probe;

// sidcar:crank_torque at run time (crank_torque.c).
typedef struct CrankTorque {
  const scCrankTorque *def;
  dJointID joint;     // the crank hinge
  double mean;        // [N m], the run's input
  double raw_last;    // hinge angle at the last read [rad]
  double angle;       // continuous crank angle [rad]
  double rpm;         // crank rate [rpm]
  double torque;      // applied in the last step [N m]
} CrankTorque;

// sidcar:gear at run time (gear.c).
typedef struct GearElement {
  dJointID joint;     // ODE transmission joint
  int housing;        // model body both axes are fixed in
  bool bevel;         // intersecting axes (else parallel)
  bool engaged;       // enabled in ODE now
  dJointFeedback fb;  // ODE's constraint force of the last step
  double torque;      // mesh torque on joint2's child about axis 2 [N m]
  double engaged_rec; // 1 engaged, 0 not (recorded)
} GearElement;

// Wall time [s] of the parts of each world step, summed while scSim.prof
// points here (bench/global_car_bench.c sets it; NULL: nothing measured).
typedef struct SimProfile {
  double drives;   // prescribed drive motions
  double collide;  // ODE collision and contact joints
  double forces;   // the force registry and external torques
  double step;     // dWorldStep (or dWorldQuickStep)
  double after;    // clutch, brake and gear reads after the step
} SimProfile;

struct scSim {
  const scModel *model;
  scSimOptions opt;
  dWorldID world;
  dJointGroupID joints;
  dBodyID *body;            // nbody; 0 for the world body
  scPose *link_in_body;     // nlink: link frame in its ODE body frame
  scPose *link_zero;        // nlink: world pose at the zero configuration
  dJointID *joint_id;       // njoint; 0 for fixed/floating/driven joints
  scAxisSid *axis_sid;      // nsid
  scOdeBushing *bushing;    // nbushing
  JointDamping *damping;    // njoint entries max
  int ndamping;
  Drive *drive;             // ndrive
  GearElement *gear;        // ngear (gear.c)
  int gear_selected;        // the run's input `gear` (0: neutral)
  CrankTorque *crank;       // ncrank_torque (crank_torque.c)
  struct EngineElement *engine; // nengine (engine_element.c)
  struct TireElement *tire;  // model ntire (tire.c)
  struct ClutchElement *clutch; // model nclutch (clutch.c)
  scOdeShaft *shaft;        // model nshaft (shaft.c)
  struct BrakeElement *brake; // model nbrake (brake.c)
  struct DamperElement *damper; // model ndamper (damper.c)
  struct VehicleProbes *vehicle; // free root with tires (vehicle.c)
  int nengine;
  scForceRegistry *forces;
  double (*vel_prev)[3];    // nbody x opt.accel_steps: the velocities of
                            // the last accel_steps steps, a ring indexed
                            // by the step count
  double (*acc)[3];         // nbody
  double (*ext_torque)[3];  // nbody: external torque [N m] for the next
                            // step (or the whole of a settle)
  // Collision (contact.c): moving geoms collide with the static ones and
  // the ground only.
  dSpaceID moving_space, static_space;
  dJointGroupID contacts;
  dGeomID ground;
  // Collision meshes: ODE's trimesh data and the arrays it points into.
  dTriMeshDataID *trimesh;
  double **trimesh_vertices;
  dTriIndex **trimesh_indices;
  int ntrimesh;
  int ncontact_last;
  Probe *probe;
  int nprobe, probe_cap;
  double time;
  long steps;
  SimProfile *prof;         // NULL unless a benchmark times the steps
};

// The ODE body of a link (0 for the world and links fixed to it).
dBodyID scs_link_body(const scSim *s, int link);
// World pose of a link now.
scPose scs_link_world(const scSim *s, int link);
scPose scs_pose_from_ode(dBodyID b);
void scs_pose_to_ode(const scPose *p, dBodyID b);
// Adds a recorded column "name[unit]" read from *src after every step
// (src must stay valid for the run). False when out of memory.
bool scs_add_probe(scSim *s, const char *name, const double *src);
// Probes "<element>.<what[k]>" reading src[k], k < n; false with "out of
// memory" in err.
bool scs_add_probes(scSim *s, const char *element, const char *const what[],
                    const double *const src[], int n, scError *err);

// Builders of the driveline elements, called from sc_sim_create.
bool scs_build_gears(scSim *s, scError *err);        // gear.c
// Reads each mesh's torque after the ODE step (gear.c).
void scs_gears_after_step(scSim *s);
// Gear play off while the model settles (begin true), back after it.
void scs_gears_settle(scSim *s, bool begin);
// True when gear g is engaged now (always, without `select`).
bool scs_gear_engaged(const scSim *s, int g);
bool scs_build_crank_torques(scSim *s, scError *err); // crank_torque.c
// sidcar:engine elements (engine_element.c); scs_free_engines in destroy.
typedef struct EngineElement EngineElement;
bool scs_build_engines(scSim *s, scError *err);
// Holds every crank while the model settles (true), lets go after (false).
void scs_engines_hold(scSim *s, bool hold);
void scs_free_engines(scSim *s);
// sidcar:tire elements (tire.c); scs_free_tires in destroy.
typedef struct TireElement TireElement;
bool scs_build_tires(scSim *s, scError *err);
void scs_free_tires(scSim *s);
// sidcar:clutch elements (clutch.c): built after the joints; after_step
// reads each motor's torque after the ODE step; refresh zeroes the
// friction work and reads the rates (after sc_sim_settle, sc_sim_spin).
typedef struct ClutchElement ClutchElement;
bool scs_build_clutches(scSim *s, scError *err);
void scs_clutches_after_step(scSim *s);
void scs_clutches_refresh(scSim *s);
// True when clutch i has a capacity > 0 now (sc_sim_spin passes a start
// rate across it).
bool scs_clutch_engaged(const scSim *s, int i);
void scs_free_clutches(scSim *s);
// sidcar:shaft elements (shaft.c): built after the joints; settle sets
// each SID state at its twist after sc_sim_settle zeroed the velocities;
// restart forgets the last step after velocities were set (sc_sim_spin).
bool scs_build_shafts(scSim *s, scError *err);
void scs_shafts_settle(scSim *s);
void scs_shafts_restart(scSim *s);
void scs_free_shafts(scSim *s);
// sidcar:brake elements (brake.c): like the clutches.
typedef struct BrakeElement BrakeElement;
bool scs_build_brakes(scSim *s, scError *err);
void scs_brakes_after_step(scSim *s);
void scs_brakes_refresh(scSim *s);
void scs_free_brakes(scSim *s);
// sidcar:damper elements (damper.c): after the joints; fails when a
// curve's steepest slope breaks c dt / m_eff < 2.
typedef struct DamperElement DamperElement;
bool scs_build_dampers(scSim *s, scError *err);
void scs_free_dampers(scSim *s);
// Vehicle probes (vehicle.c) of a free root body with tires: speed,
// accelerations in its axes, pitch; update after each step and settle.
bool scs_build_vehicle(scSim *s, scError *err);
void scs_vehicle_update(scSim *s);
void scs_free_vehicle(scSim *s);
// World axis line of a revolute/continuous joint now: a point and the unit
// axis (gear.c).
void scs_joint_line(const scSim *s, int joint, double p[3], double a[3]);

// contact.c: ODE geoms for the model's collision shapes (and the ground
// plane when asked), and the contact joints of one step.
bool scs_build_collision(scSim *s, scError *err);
void scs_collide(scSim *s);
void scs_collision_destroy(scSim *s);

#endif
