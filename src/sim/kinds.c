// The kind table: every element kind a run builds, in the order they are
// built, step, settle and add their forces (and destroyed in reverse).
// The order is part of the results: it fixes ODE's joint creation and the
// summation of forces. A new kind is one model file (src/model/ext_*.c
// and its row in ext.c), one sim file and one row here.
#include "sim_internal.h"

extern const scSimKind sc_kind_axis_sid, sc_kind_bushing,
    sc_kind_joint_damping, sc_kind_drive, sc_kind_crank_torque,
    sc_kind_engine, sc_kind_tire, sc_kind_damper, sc_kind_shaft,
    sc_kind_brake, sc_kind_link_torque, sc_kind_rotors, sc_kind_vehicle;

enum { kMaxKinds = 64 };

static const scSimKind *table[kMaxKinds] = {
    &sc_kind_axis_sid,      // sidcar:sid on hinge and slider axes
    &sc_kind_bushing,       // sidcar:bushing, 6-DOF
    &sc_kind_joint_damping, // URDF <dynamics damping>
    &sc_kind_drive,         // sidcar:drive, prescribed motion
    &sc_kind_collision,     // <collision> shapes, ground, contacts
    &sc_kind_gear,          // sidcar:gear meshes
    &sc_kind_crank_torque,  // sidcar:crank_torque
    &sc_kind_engine,        // sidcar:engine
    &sc_kind_tire,          // sidcar:tire
    &sc_kind_clutch,        // sidcar:clutch
    &sc_kind_damper,        // sidcar:damper
    &sc_kind_shaft,         // sidcar:shaft
    &sc_kind_brake,         // sidcar:brake
    &sc_kind_link_torque,   // external torques on links
    &sc_kind_rotors,        // sidcar:rotors model="reduced": last of the
                            // forces (it moves the rotors' to the housing)
    &sc_kind_vehicle,       // vehicle probes of a free body with tires
};
static int count = 16;

int scs_kind_table(const scSimKind *const **out) {
  *out = table;
  return count;
}

bool sc_sim_register_kind(const scSimKind *kind) {
  if (!kind || !kind->build || count == kMaxKinds) return false;
  table[count++] = kind;
  return true;
}
