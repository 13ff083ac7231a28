/// @file model.h
/// The model: an immutable description of a mechanism, loaded from URDF plus
/// the sidcar: extension elements. Never written after loading (MuJoCo's
/// mjModel); everything that changes during a run lives in the simulation's
/// data. Flat arrays indexed by int; -1 means "none" (or "the world" where
/// a link is expected). SI units throughout.
///
/// Frames: every link has its URDF link frame. ODE wants a body's frame at
/// its centre of mass, so the model keeps the two apart: a link's inertial
/// pose is its COM frame in the link frame, and a body (one or more links
/// merged through fixed joints) has its COM and combined inertia expressed
/// in the frame of its root link.
#ifndef SIDCAR_MODEL_H
#define SIDCAR_MODEL_H

#include <stdbool.h>
#include <stdio.h>
#include <stddef.h>

#include "sidcar/engine.h"
#include "sidcar/error.h"
#include "sidcar/pose.h"
#include "sidcar/sid.h"
#include "sidcar/tire_law.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum scGeomType {
  SC_GEOM_BOX = 0,      ///< size = full edge lengths x, y, z [m]
  SC_GEOM_CYLINDER = 1, ///< size[0] = radius, size[1] = length along z [m]
  SC_GEOM_SPHERE = 2,   ///< size[0] = radius [m]
  SC_GEOM_MESH = 3,     ///< mesh file; size = scale x, y, z [-]
} scGeomType;

/// A visual or collision shape of a link.
typedef struct scGeom {
  scGeomType type;
  double size[3];   ///< see scGeomType
  char *mesh_uri;   ///< mesh filename as written (MESH), else NULL
  char *mesh_path;  ///< resolved file path, NULL if it was not found
  scPose origin;    ///< geometry frame in the link frame
  double rgba[4];   ///< colour [0..1] (visuals: from the material)
  int link;         ///< owning link
  int line;         ///< source line of the <visual>/<collision>
} scGeom;

/// A URDF link.
typedef struct scLink {
  char *name;
  int line;            ///< source line of <link>
  double mass;         ///< [kg]; 0 when <inertial> is absent
  bool has_inertial;   ///< false: no <inertial> element
  scPose inertial;     ///< COM frame in the link frame
  double inertia[6];   ///< ixx, ixy, ixz, iyy, iyz, izz about the COM,
                       ///< in the inertial frame's axes [kg m^2]
  int parent_joint;    ///< joint whose child this is; -1 for the root
  int body;            ///< body it belongs to (after fixed-joint merging)
  scPose in_body;      ///< this link's frame in its body's root-link frame
  int visual_first, visual_count;       ///< range in scModel.visual
  int collision_first, collision_count; ///< range in scModel.collision
} scLink;

typedef enum scJointType {
  SC_JOINT_FIXED = 0,
  SC_JOINT_REVOLUTE = 1,   ///< hinge with limits
  SC_JOINT_CONTINUOUS = 2, ///< hinge without limits
  SC_JOINT_PRISMATIC = 3,  ///< slider
  SC_JOINT_FLOATING = 4,   ///< 6 DOF, no constraint
  SC_JOINT_PLANAR = 5,     ///< motion in the plane normal to axis
} scJointType;

/// A URDF joint (a tree edge).
typedef struct scJoint {
  char *name;
  int line;
  scJointType type;
  int parent, child;    ///< link indices
  scPose origin;        ///< child link frame in the parent link frame at q=0
  double axis[3];       ///< unit axis in the joint (= child link) frame
  bool has_limits;      ///< lower/upper apply (revolute, prismatic)
  double lower, upper;  ///< position limits [rad or m]
  double effort;        ///< [N m or N]; 0 if not given
  double velocity;      ///< [rad/s or m/s]; 0 if not given
  double damping;       ///< viscous <dynamics damping> [N m s/rad or N s/m]
  double friction;      ///< Coulomb <dynamics friction> [N m or N]
  int sid;              ///< index into scModel.sid, -1 if none
} scJoint;

/// One rigid body of the simulation: links merged through fixed joints.
typedef struct scBody {
  int root_link;       ///< the link whose frame is the body's reference
  double mass;         ///< total mass [kg]
  double com[3];       ///< centre of mass in the root link frame [m]
  double inertia[6];   ///< ixx..izz about com, root-link axes [kg m^2]
  int parent_joint;    ///< moving joint (or -1 root) that holds the body
  bool is_world;       ///< the fixed ground (root link named "world" and
                       ///< the links fixed to it): no ODE body is made
  bool reduced;        ///< a piston or con-rod of a reduced sidcar:engine
                       ///< (model="reduced"): a reduced coordinate of the
                       ///< crank angle, its mass carried by the block's
                       ///< ODE body; its own ODE body is kinematic, placed
                       ///< by the engine (drawn, recorded), in no island
  bool rotor;          ///< turns on a hinge of a reduced sidcar:rotors: its
                       ///< spin is a coordinate of the rotors' own solve,
                       ///< its mass carried by the housing's ODE body; its
                       ///< own ODE body is kinematic, placed each step
} scBody;

/// sidcar:sid on a joint axis (hinge: torsion; slider: axial).
typedef struct scJointSid {
  char *name;          ///< element name (defaults to the joint's)
  int line;
  int joint;
  double offset;       ///< joint position where spl(x) has x = 0 [rad or m]
  scSidParams params;  ///< owns its curve table (sc_curve_release)
} scJointSid;

/// sidcar:bushing: a 6-DOF SID element between two links (or a link and the
/// world) at a frame given in each. Channels 0..2: translation of frame 2
/// relative to frame 1 along frame 1's x, y, z [m]; 3..5: the rotation
/// vector of frame 2 relative to frame 1 [rad].
typedef struct scBushing {
  char *name;
  int line;
  int link1, link2;         ///< link indices; link1 may be -1 (world)
  scPose frame1, frame2;    ///< bushing frame in each link's frame (in the
                            ///< world frame for link1 = -1)
  scSidParams channel[6];   ///< each owns its curve table
} scBushing;

typedef enum scLoopType {
  SC_LOOP_REVOLUTE = 0,  ///< hinge about axis (a con-rod on a crank pin)
  SC_LOOP_SPHERICAL = 1, ///< ball joint
  SC_LOOP_PRISMATIC = 2, ///< slider along axis (a piston in its bore)
  SC_LOOP_FIXED = 3,
} scLoopType;

/// sidcar:loop: a joint that closes a kinematic loop URDF's tree can't.
typedef struct scLoopJoint {
  char *name;
  int line;
  scLoopType type;
  int link1, link2;       ///< link indices (link1 may be -1: the world)
  scPose frame1, frame2;  ///< joint frame in each link's frame; they
                          ///< coincide when the loop is closed
  double axis[3];         ///< unit axis in frame 1 (revolute, prismatic)
  bool project;           ///< project="true": after every step the bodies
                          ///< joined to it are moved onto their joints
                          ///< (src/sim/loop_projection.c)
} scLoopJoint;

/// sidcar:gear: joint2's rate = ratio * joint1's rate, with backlash. The
/// rates are the child bodies' rates about their axes relative to the
/// housing, the body both axes are fixed in (docs/urdf-extensions.md).
typedef struct scGear {
  char *name;
  int line;
  int joint1, joint2;   ///< hinge joints (revolute/continuous)
  double ratio;         ///< [-], may be negative (external mesh)
  double backlash;      ///< total angular play at joint2 [rad], >= 0
  int select;           ///< 0: always engaged; N >= 1: engaged while the
                        ///< run's input `gear` is N
} scGear;

/// sidcar:drive: a joint whose position is prescribed (a shaker table, a
/// steering input). Its child body is moved kinematically; the position
/// comes from the run's excitation (0 when none).
typedef struct scDrive {
  char *name;
  int line;
  int joint;  ///< a revolute, continuous or prismatic joint
} scDrive;

/// sidcar:crank_torque: the torque of an inline 4-cylinder 4-stroke engine
/// on its crank hinge (docs/driveline.md): the mean torque (a run input,
/// `crank_torque.<name>` [N m]) plus the engine's 2nd order (the firing
/// order), from gas pressure and from the reciprocating masses:
///   T = T_m + (gas_order2 T_m - 2 m_osc r^2 w^2) sin(2 theta)
/// with theta the crank angle from cylinder 1's TDC (the joint position)
/// and w the crank rate. The torque acts on the joint's child (+axis) with
/// its reaction on the parent.
typedef struct scCrankTorque {
  char *name;
  int line;
  int joint;          ///< the crank's revolute/continuous joint
  double gas_order2;  ///< order-2 gas-torque amplitude / mean torque [-]
  double osc_mass;    ///< reciprocating mass per cylinder [kg], >= 0
  double crank_radius;///< crank throw r = stroke / 2 [m], >= 0
} scCrankTorque;

/// sidcar:engine: a reciprocating engine on the mechanism: gas forces on
/// the pistons (reaction on the block), starter, friction and dyno torques
/// on the crank (docs/engine.md).
typedef struct scEngineDef {
  char *name;
  int line;
  int crank;                       ///< the crank's hinge joint (parent: block)
  int npiston;                     ///< = params.ncyl
  int piston[SC_ENGINE_MAX_CYL];   ///< prismatic joints, cylinder 1 first
  /// model="reduced": the pistons and con-rods are not dynamic bodies but
  /// reduced coordinates of the crank angle (exact slider-crank
  /// kinematics, their inertia and gas forces applied to crank and block;
  /// docs/engine.md); false: "multibody", the mechanism in ODE.
  bool reduced;
  int rod_joint[SC_ENGINE_MAX_CYL]; ///< reduced: each con-rod's crank-pin
                                    ///< hinge (parent in the crankshaft)
  int pin_loop[SC_ENGINE_MAX_CYL];  ///< reduced: the sidcar:loop joining
                                    ///< con-rod and piston (piston pin)
  scEngineParams params;
} scEngineDef;

/// sidcar:tire: a slip-based tire on a wheel hinge's child (the wheel),
/// rolling on the run's ground plane (docs/tire.md).
typedef struct scTire {
  char *name;
  int line;
  int joint;            ///< the wheel's revolute/continuous joint
  scTireParams params;
} scTire;

/// sidcar:clutch: a dry friction clutch between the child bodies of two
/// hinges on a common axis (flywheel: joint1's child, disc: joint2's),
/// about joint1's axis. Capacity = engagement x surfaces x mu x
/// clamp_force x radius, the engagement (0..1) a run input
/// (docs/clutch.md).
typedef struct scClutch {
  char *name;
  int line;
  int joint1, joint2;   ///< revolute/continuous joints
  double mu;            ///< friction coefficient of the facings [-]
  double clamp_force;   ///< clamp (diaphragm spring) force, fully
                        ///< engaged [N]
  double radius;        ///< effective friction radius [m]
  double surfaces;      ///< friction surfaces (2 for a single plate)
  double lock_speed;    ///< |slip| below which it reports locked [rad/s]
} scClutch;

/// sidcar:damper: a shock absorber on a slider or hinge axis: -F(rate)
/// along the joint axis between parent and child (docs/urdf-extensions.md).
typedef struct scDamper {
  char *name;
  int line;
  int joint;            ///< revolute, continuous or prismatic
  scCurve curve;        ///< F [N or N m] of the rate [m/s or rad/s]:
                        ///< monotone through 0:0; owns its table
} scDamper;

/// sidcar:shaft: a half-shaft, torsional SID between two links (link1 may
/// be -1, the world) about the line from point1 (the inner CV joint centre,
/// in link1's frame) to point2 (the outer one, in link2's frame), taken
/// anew at every step. It carries only a torque about that line; the twist
/// is the integral of the relative rate about it (docs/urdf-extensions.md).
typedef struct scShaft {
  char *name;
  int line;
  int link1, link2;     ///< link indices; link1 may be -1 (world)
  double point1[3];     ///< inner joint centre in link1's frame [m]
  double point2[3];     ///< outer joint centre in link2's frame [m]
  scSidParams params;   ///< twist [rad] to torque [N m]; owns its table
} scShaft;

/// sidcar:brake: a friction brake on a hinge between its parent (or the
/// world) and its child. Capacity = brake input (0..1, a run input) x
/// torque_max (docs/urdf-extensions.md).
typedef struct scBrake {
  char *name;
  int line;
  int joint;            ///< revolute/continuous joint
  double torque_max;    ///< capacity at full input [N m], >= 0
  double lock_speed;    ///< |slip| below which it reports locked [rad/s]
} scBrake;

/// A problem that does not stop loading or checking (a missing visual
/// mesh, a massless link on a moving joint): what keeps a file from being
/// simulated is a warning with `blocks_run`, and `sidcar run` refuses it.
typedef struct scDiagnostic {
  char *message;     ///< "file:line: link 'x': ..."
  bool blocks_run;   ///< true: the model cannot be simulated
} scDiagnostic;

enum { SC_ROTORS_MAX = 16 };

/// sidcar:rotors: the rotors that spin about axes fixed in one housing (an
/// engine block with its gearbox): hinges whose parent is the housing or
/// another of them. model="reduced": they make no ODE constraint rows; their
/// spins are coordinates of one small implicit solve with the gear meshes,
/// clutches and hinge motors between them (src/sim/rotors.c), their masses
/// ride on the housing's ODE body (docs/driveline.md). "multibody" (the
/// default): hinges in ODE, as without the element.
typedef struct scRotors {
  char *name;
  int line;
  int housing;                 ///< model body the axes are fixed in
  int njoint;
  int joint[SC_ROTORS_MAX];    ///< the hinges, each after its parent's
  bool reduced;                ///< model="reduced"
} scRotors;

typedef struct scModel {
  char *path;          ///< file it was loaded from
  char *name;          ///< <robot name>
  // Each array with its count: array[0 .. count - 1].
  int nlink;           ///< links
  scLink *link;        ///< nlink; link[0] is the root
  int njoint;          ///< joints (the edges of URDF's tree)
  scJoint *joint;      ///< njoint
  int nbody;           ///< bodies (links merged through fixed joints)
  scBody *body;        ///< nbody; body[0] holds the root link
  int nvisual;         ///< visual shapes of all links
  scGeom *visual;      ///< nvisual (scLink.visual_first/count index it)
  int ncollision;      ///< collision shapes of all links
  scGeom *collision;   ///< ncollision (scLink.collision_first/count)
  int nsid;            ///< sidcar:sid on joint axes
  scJointSid *sid;     ///< nsid
  int nbushing;        ///< sidcar:bushing
  scBushing *bushing;  ///< nbushing
  int nloop;           ///< sidcar:loop
  scLoopJoint *loop;   ///< nloop
  int ngear;           ///< sidcar:gear
  scGear *gear;        ///< ngear
  int ndrive;          ///< sidcar:drive
  scDrive *drive;      ///< ndrive
  int nengine;         ///< sidcar:engine
  scEngineDef *engine; ///< nengine
  int ncrank_torque;   ///< sidcar:crank_torque
  scCrankTorque *crank_torque; ///< ncrank_torque
  int ntire;           ///< sidcar:tire
  scTire *tire;        ///< ntire
  int nclutch;         ///< sidcar:clutch
  scClutch *clutch;    ///< nclutch
  int ndamper;         ///< sidcar:damper
  scDamper *damper;    ///< ndamper
  int nshaft;          ///< sidcar:shaft
  scShaft *shaft;      ///< nshaft
  int nbrake;          ///< sidcar:brake
  scBrake *brake;      ///< nbrake
  int nrotors;         ///< sidcar:rotors
  scRotors *rotors;    ///< nrotors
  int ndiag;           ///< diagnostics (warnings)
  scDiagnostic *diag;  ///< ndiag, in file order
  int next;                ///< elements of registered kinds
  struct scModelExt *ext;  ///< next, in file order (sidcar/model_ext.h)
} scModel;

/// One attribute set over the file's (`sidcar run --set NAME=VALUE`,
/// docs/run.md): NAME is [KIND:]ELEMENT.[CHILD.]...ATTR, ELEMENT a
/// sidcar: element's name (KIND: its kind, `bushing`, ... where names
/// clash), or `link:NAME` / `joint:NAME` (with the short forms
/// link:NAME.mass|ixx..izz and joint:NAME.lower|upper|effort|velocity|
/// damping|friction); a CHILD by its tag, where only one has it, or by
/// its axis, side or name ('+' for the blanks: `rx+ry+rz`). VALUE is
/// written in as if the file said it, so it is checked like the file.
typedef struct scOverride {
  const char *name;  ///< "mount_engine.z.k"
  const char *value; ///< "2.4e5"
} scOverride;

/// How to load.
typedef struct scLoadOptions {
  /// Colon-separated directories searched for package://NAME/... : a
  /// package NAME is DIR/NAME. NULL: the environment's ROS_PACKAGE_PATH.
  const char *package_path;
} scLoadOptions;

/// Loads and validates a URDF file. On bad input returns NULL with
/// "file:line: what is wrong" in err. Never aborts on user data.
scModel *sc_model_load_urdf(const char *path, const scLoadOptions *opt,
                            scError *err);

/// sc_model_load_urdf with the n attributes `ov` set over the file's, in
/// order. A name that matches nothing, or a value the loader rejects,
/// fails with "option --set NAME=VALUE: what is wrong".
scModel *sc_model_load_urdf_set(const char *path, const scLoadOptions *opt,
                                const scOverride *ov, int n, scError *err);

/// The names --set takes in the file at `path` that match the glob
/// `pattern` (`*` any run of characters, `?` one, the rest literal): every
/// attribute written on a sidcar: element or its children
/// ("mount_engine.z.loss"), and the short forms of links ("link:NAME.mass",
/// the inertia's) and joints (their limits and dynamics), in file order.
/// *names: a malloc'd array of *n malloc'd strings (sc_model_settable_free).
/// False with "file:line: ..." in err when the file is not XML.
bool sc_model_settable(const char *path, const char *pattern, char ***names,
                       int *n, scError *err);
void sc_model_settable_free(char **names, int n);

/// The same from a buffer (the fuzzer's entry); `name` stands for the file
/// in messages and relative mesh paths resolve against `base_dir` (NULL:
/// the current directory).
scModel *sc_model_load_urdf_string(const char *xml, size_t len,
                                   const char *name, const char *base_dir,
                                   const scLoadOptions *opt, scError *err);

/// World pose of every link at the zero configuration (all joint positions
/// 0, the root link at the world origin): out has nlink entries.
void sc_model_link_poses_zero(const scModel *m, scPose *out);

/// Frees a model (NULL is fine).
void sc_model_free(scModel *m);

/// Index of the link/joint with this name, or -1.
int sc_model_link_index(const scModel *m, const char *name);
int sc_model_joint_index(const scModel *m, const char *name);

/// True if any diagnostic blocks a run (the first one's message in err).
bool sc_model_blocks_run(const scModel *m, scError *err);

/// Degrees of freedom: 6 for the root body unless the root link is named
/// "world" (then it is the fixed ground, as in Gazebo and Drake), plus
/// each joint's (revolute/continuous/prismatic 1, planar 3, floating 6),
/// minus the constraints of the loop joints (revolute 5, spherical 3,
/// prismatic 5, fixed 6). Bushings add no constraint. The joints and
/// loops of a reduced engine's pistons and con-rods count for nothing.
int sc_model_dof(const scModel *m);

/// True if loop i joins a reduced engine's piston or con-rod (scBody
/// .reduced): a run makes no ODE joint for it.
bool sc_model_loop_reduced(const scModel *m, int i);

/// True if the root link is the world (named "world").
bool sc_model_root_is_world(const scModel *m);

/// Writes a summary of the model's sidcar: elements, kind by kind, as
/// `sidcar check` prints it (each kind's model file describes its own).
void sc_model_describe_elements(const scModel *m, FILE *out);

#ifdef __cplusplus
}
#endif

#endif
