// Internal to the simulation layer: the run data (struct scSim) and the
// helpers that element builders share. One element kind a file (sim.c:
// bodies, joints, loops, SID elements, drives; more kinds add a builder
// here and one call in sc_sim_create).
#ifndef SIDCAR_SIM_INTERNAL_H
#define SIDCAR_SIM_INTERNAL_H

#include "sidcar/sim.h"
#include "sidcar/clutch.h"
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
  dJointID *gear;           // ngear: ODE transmission joints (gear.c)
  CrankTorque *crank;       // ncrank_torque (crank_torque.c)
  struct EngineElement *engine; // nengine (engine_element.c)
  struct TireElement *tire;  // model ntire (tire.c)
  struct ClutchElement *clutch; // model nclutch (clutch.c)
  int nengine;
  scForceRegistry *forces;
  double (*vel_prev)[3];    // nbody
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

// Builders of the driveline elements, called from sc_sim_create.
bool scs_build_gears(scSim *s, scError *err);        // gear.c
bool scs_build_crank_torques(scSim *s, scError *err); // crank_torque.c
// sidcar:engine elements (engine_element.c); scs_free_engines in destroy.
typedef struct EngineElement EngineElement;
bool scs_build_engines(scSim *s, scError *err);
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
// World axis line of a revolute/continuous joint now: a point and the unit
// axis (gear.c).
void scs_joint_line(const scSim *s, int joint, double p[3], double a[3]);

// contact.c: ODE geoms for the model's collision shapes (and the ground
// plane when asked), and the contact joints of one step.
bool scs_build_collision(scSim *s, scError *err);
void scs_collide(scSim *s);
void scs_collision_destroy(scSim *s);

#endif
