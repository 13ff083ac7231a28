// Models built by hand for the renderer's tests and benchmark (no URDF
// loader needed): a unit box, and a toy car of 40 primitives on 6 links.
#ifndef SIDCAR_TESTS_RENDER_FIXTURES_H
#define SIDCAR_TESTS_RENDER_FIXTURES_H

#include <math.h>
#include <string.h>

#include "sidcar/model.h"

enum { kFixtureMaxLinks = 8, kFixtureMaxVisuals = 48 };

typedef struct Fixture {
  scModel model;
  scLink link[kFixtureMaxLinks];
  scGeom visual[kFixtureMaxVisuals];
  scPose pose[kFixtureMaxLinks]; // world pose of each link
} Fixture;

static inline scPose fixture_pose(double x, double y, double z, double roll,
                                  double pitch, double yaw) {
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  double cr = cos(roll / 2), sr = sin(roll / 2), cp = cos(pitch / 2),
         sp = sin(pitch / 2), cy = cos(yaw / 2), sy = sin(yaw / 2);
  scPose p = {{x, y, z},
              {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
               cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy}};
  return p;
}

static inline void fixture_init(Fixture *f, const char *name) {
  memset(f, 0, sizeof *f);
  f->model.name = (char *)name;
  f->model.link = f->link;
  f->model.visual = f->visual;
}

static inline int fixture_link(Fixture *f, const char *name, scPose world) {
  int i = f->model.nlink++;
  f->link[i].name = (char *)name;
  f->link[i].parent_joint = -1;
  f->link[i].visual_first = f->model.nvisual;
  f->pose[i] = world;
  return i;
}

static inline scGeom *fixture_visual(Fixture *f, int link, scGeomType type,
                                     double s0, double s1, double s2,
                                     scPose origin, double r, double g,
                                     double b) {
  scGeom *v = &f->visual[f->model.nvisual++];
  v->type = type;
  v->size[0] = s0;
  v->size[1] = s1;
  v->size[2] = s2;
  v->origin = origin;
  v->rgba[0] = r;
  v->rgba[1] = g;
  v->rgba[2] = b;
  v->rgba[3] = 1.0;
  v->link = link;
  f->link[link].visual_count++;
  return v;
}

static inline scPose fixture_identity(void) {
  return fixture_pose(0, 0, 0, 0, 0, 0);
}

// One link at `pose` with a unit box (edges 1 m) of colour rgb.
static inline void fixture_unit_box(Fixture *f, scPose pose, double r, double g,
                                    double b) {
  fixture_init(f, "box");
  int l = fixture_link(f, "box", pose);
  fixture_visual(f, l, SC_GEOM_BOX, 1, 1, 1, fixture_identity(), r, g, b);
}

// A toy car of 40 primitives (19 boxes, 15 cylinders, 6 spheres) on 5
// links: body, cabin, glass, bumpers, lights, mirrors, an engine on three
// mounts, axles, a driveshaft, an exhaust, four wheels with hubs. x
// forward, y left, z up; the wheels spun by `wheel_angle` [rad], the whole
// car moved forward by `x` [m].
static inline void fixture_car(Fixture *f, double x, double wheel_angle) {
  fixture_init(f, "toy_car");
  const double R = 0.31, track = 0.78, base = 1.35;
  int body = fixture_link(f, "chassis", fixture_pose(x, 0, R, 0, 0, 0));
  const double red[3] = {0.75, 0.12, 0.10}, dark[3] = {0.15, 0.15, 0.17},
               grey[3] = {0.55, 0.56, 0.58}, glass[3] = {0.35, 0.5, 0.65};
#define V(link, t, a, b, c, o, col)                                            \
  fixture_visual(f, link, t, a, b, c, o, col[0], col[1], col[2])
  V(body, SC_GEOM_BOX, 3.6, 1.62, 0.55, fixture_pose(0, 0, 0.28, 0, 0, 0), red);
  V(body, SC_GEOM_BOX, 1.8, 1.44, 0.5, fixture_pose(-0.25, 0, 0.78, 0, 0, 0),
    red);
  V(body, SC_GEOM_BOX, 0.06, 1.3, 0.4, fixture_pose(0.66, 0, 0.76, 0, -0.5, 0),
    glass);
  V(body, SC_GEOM_BOX, 0.06, 1.3, 0.38,
    fixture_pose(-1.16, 0, 0.76, 0, 0.45, 0), glass);
  V(body, SC_GEOM_BOX, 1.5, 0.04, 0.34, fixture_pose(-0.25, 0.72, 0.8, 0, 0, 0),
    glass);
  V(body, SC_GEOM_BOX, 1.5, 0.04, 0.34,
    fixture_pose(-0.25, -0.72, 0.8, 0, 0, 0), glass);
  V(body, SC_GEOM_BOX, 0.12, 1.66, 0.16, fixture_pose(1.84, 0, 0.12, 0, 0, 0),
    dark);
  V(body, SC_GEOM_BOX, 0.12, 1.66, 0.16, fixture_pose(-1.84, 0, 0.12, 0, 0, 0),
    dark);
  const double light[3] = {0.95, 0.92, 0.7}, tail[3] = {0.9, 0.05, 0.05};
  for (int s = -1; s <= 1; s += 2) {
    V(body, SC_GEOM_SPHERE, 0.09, 0, 0,
      fixture_pose(1.79, 0.6 * s, 0.38, 0, 0, 0), light);
    V(body, SC_GEOM_BOX, 0.04, 0.3, 0.1,
      fixture_pose(-1.81, 0.6 * s, 0.4, 0, 0, 0), tail);
    V(body, SC_GEOM_BOX, 0.1, 0.04, 0.04,
      fixture_pose(0.55, 0.83 * s, 0.5, 0, 0, 0), dark); // mirror arm
    V(body, SC_GEOM_BOX, 0.06, 0.14, 0.1,
      fixture_pose(0.55, 0.9 * s, 0.55, 0, 0, 0), red); // mirror
  }
  // Underbody: engine on three mounts, axles, driveshaft, exhaust.
  V(body, SC_GEOM_BOX, 0.55, 0.6, 0.45, fixture_pose(1.3, 0, 0.05, 0, 0, 0),
    grey);
  V(body, SC_GEOM_CYLINDER, 0.05, 0.08, 0,
    fixture_pose(1.3, 0.34, 0.1, M_PI / 2, 0, 0), dark);
  V(body, SC_GEOM_CYLINDER, 0.05, 0.08, 0,
    fixture_pose(1.3, -0.34, 0.1, M_PI / 2, 0, 0), dark);
  V(body, SC_GEOM_CYLINDER, 0.05, 0.08, 0,
    fixture_pose(1.0, 0, -0.05, 0, M_PI / 2, 0), dark);
  V(body, SC_GEOM_CYLINDER, 0.03, 2 * track - 0.2, 0,
    fixture_pose(base, 0, 0, M_PI / 2, 0, 0), grey);
  V(body, SC_GEOM_CYLINDER, 0.03, 2 * track - 0.2, 0,
    fixture_pose(-base, 0, 0, M_PI / 2, 0, 0), grey);
  V(body, SC_GEOM_CYLINDER, 0.035, 2.3, 0,
    fixture_pose(-0.1, 0, -0.02, 0, M_PI / 2, 0), grey);
  V(body, SC_GEOM_CYLINDER, 0.04, 2.2, 0,
    fixture_pose(-0.6, -0.45, -0.04, 0, M_PI / 2, 0), dark);
  // Wheels: tyre, rim, hub, a spoke that shows the rotation.
  const double wx[4] = {base, base, -base, -base},
               wy[4] = {track, -track, track, -track};
  static const char *const names[4] = {"wheel_fl", "wheel_fr", "wheel_rl",
                                       "wheel_rr"};
  for (int w = 0; w < 4; ++w) {
    int l = fixture_link(f, names[w],
                         fixture_pose(x + wx[w], wy[w], R, 0, wheel_angle, 0));
    double side = wy[w] > 0 ? 1 : -1;
    scPose axle = fixture_pose(0, 0, 0, M_PI / 2, 0, 0);
    V(l, SC_GEOM_CYLINDER, R, 0.22, 0, axle, dark);
    V(l, SC_GEOM_CYLINDER, 0.2, 0.23, 0, axle, grey);
    V(l, SC_GEOM_SPHERE, 0.06, 0, 0, fixture_pose(0, 0.11 * side, 0, 0, 0, 0),
      grey);
    V(l, SC_GEOM_BOX, 0.36, 0.02, 0.05,
      fixture_pose(0, 0.12 * side, 0, 0, 0, 0), dark);
  }
#undef V
}

#endif
