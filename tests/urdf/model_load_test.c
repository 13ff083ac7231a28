// The URDF loader on the files in tests/urdf/good and on small models
// inlined next to their assertions: masses, merged inertias (parallel-axis
// theorem by hand), zero-pose kinematics, bushing and loop frames, DOF,
// SID parameters, diagnostics, and error messages.
#include <math.h>
#include <string.h>

#include "sidcar/model.h"
#include "test.h"

#ifndef SIDCAR_URDF_GOOD_DIR
#error "SIDCAR_URDF_GOOD_DIR must name tests/urdf/good"
#endif

// Pure arithmetic on numbers of order 1: round-off only.
static const double kTol = 1e-12;

static scModel *load_good(const char *file, const char *package_path) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", SIDCAR_URDF_GOOD_DIR, file);
  scLoadOptions opt = {package_path};
  scError err = {{0}};
  scModel *m = sc_model_load_urdf(path, &opt, &err);
  if (!m) fprintf(stderr, "cannot load %s: %s\n", path, err.message);
  return m;
}

static scModel *load_text(const char *xml, scError *err) {
  scLoadOptions opt = {""};
  return sc_model_load_urdf_string(xml, strlen(xml), "inline.urdf", NULL,
                                   &opt, err);
}

// Quaternions q and -q are the same rotation.
static double quat_dist(const double a[4], const double b[4]) {
  double dp = 0.0, dm = 0.0;
  for (int i = 0; i < 4; ++i) {
    dp += fabs(a[i] - b[i]);
    dm += fabs(a[i] + b[i]);
  }
  return dp < dm ? dp : dm;
}

static const double kHalfSqrt2 = 0.70710678118654752440;

static void test_merge_body_mass_com_inertia(void) {
  scModel *m = load_good("merge.urdf", NULL);
  ENSURE(m);
  ENSURE(m->nlink == 4 && m->njoint == 3 && m->nbody == 2);
  int base = sc_model_link_index(m, "base");
  int payload = sc_model_link_index(m, "payload");
  int arm = sc_model_link_index(m, "arm");
  int hand = sc_model_link_index(m, "hand");
  ENSURE(base == 0 && payload > 0 && arm > 0 && hand > 0);
  ENSURE(m->link[payload].body == m->link[base].body);
  ENSURE(m->link[hand].body == m->link[arm].body);
  ENSURE(m->link[arm].body != m->link[base].body);
  const scBody *b = &m->body[m->link[base].body];
  ENSURE(b->root_link == base && b->parent_joint == -1 && !b->is_world);
  // base: 2 kg at x = 0.1. payload: 1 kg at (0, 0.5, 0) in its frame, which
  // is at x = 1 yawed by 90 degrees: (1 - 0.5, 0, 0) = (0.5, 0, 0).
  double m1 = 2.0, x1 = 0.1, m2 = 1.0, x2 = 0.5;
  double M = m1 + m2, X = (m1 * x1 + m2 * x2) / M;
  ENSURE_NEAR(b->mass, M, kTol);
  ENSURE_NEAR(b->com[0], X, kTol);
  ENSURE_NEAR(b->com[1], 0.0, kTol);
  ENSURE_NEAR(b->com[2], 0.0, kTol);
  // payload's (0.01, 0.02, 0.03) turned by 90 degrees about z swaps x, y.
  // Parallel axis along x: y and z gain m1 (x1-X)^2 + m2 (x2-X)^2.
  double shift = m1 * (x1 - X) * (x1 - X) + m2 * (x2 - X) * (x2 - X);
  ENSURE_NEAR(b->inertia[0], 0.1 + 0.02, kTol);
  ENSURE_NEAR(b->inertia[3], 0.2 + 0.01 + shift, kTol);
  ENSURE_NEAR(b->inertia[5], 0.3 + 0.03 + shift, kTol);
  ENSURE_NEAR(b->inertia[1], 0.0, kTol);
  ENSURE_NEAR(b->inertia[2], 0.0, kTol);
  ENSURE_NEAR(b->inertia[4], 0.0, kTol);
  // the same shift from the two-mass formula m1 m2 / (m1 + m2) d^2
  ENSURE_NEAR(shift, m1 * m2 / M * (x2 - x1) * (x2 - x1), kTol);
  // payload's frame in the body: x = 1, yaw 90 degrees
  const scPose *pb = &m->link[payload].in_body;
  double yaw90[4] = {kHalfSqrt2, 0, 0, kHalfSqrt2};
  ENSURE_NEAR(pb->p[0], 1.0, kTol);
  ENSURE(quat_dist(pb->q, yaw90) < 1e-12);
  // arm body: arm 0.5 kg at z = 0.25 and hand 0.25 kg at z = 0.5, arm frame
  const scBody *ab = &m->body[m->link[arm].body];
  double ma = 0.5, za = 0.25, mh = 0.25, zh = 0.5, Ma = ma + mh;
  double Za = (ma * za + mh * zh) / Ma;
  ENSURE(ab->root_link == arm);
  ENSURE(ab->parent_joint == m->link[arm].parent_joint);
  ENSURE_NEAR(ab->mass, Ma, kTol);
  ENSURE_NEAR(ab->com[2], Za, kTol);
  double sh = ma * (za - Za) * (za - Za) + mh * (zh - Za) * (zh - Za);
  ENSURE_NEAR(ab->inertia[0], 0.01 + 0.001 + sh, kTol);
  ENSURE_NEAR(ab->inertia[3], 0.01 + 0.001 + sh, kTol);
  ENSURE_NEAR(ab->inertia[5], 0.001 + 0.001, kTol);
  sc_model_free(m);
}

static void test_merge_kinematics_and_joint(void) {
  scModel *m = load_good("merge.urdf", NULL);
  ENSURE(m);
  // 4 bodies of freedom? no: a free root (6) and one revolute joint (1)
  ENSURE(!sc_model_root_is_world(m));
  ENSURE(sc_model_dof(m) == 7);
  scPose pose[4];
  sc_model_link_poses_zero(m, pose);
  int arm = sc_model_link_index(m, "arm");
  int hand = sc_model_link_index(m, "hand");
  // shoulder: z = 0.05, pitch 90 degrees (the arm's z turns into world x);
  // the hand is 0.5 along the arm's z: world (0.5, 0, 0.05)
  double pitch90[4] = {kHalfSqrt2, 0, kHalfSqrt2, 0};
  ENSURE_NEAR(pose[arm].p[2], 0.05, kTol);
  ENSURE(quat_dist(pose[arm].q, pitch90) < 1e-12);
  ENSURE_NEAR(pose[hand].p[0], 0.5, kTol);
  ENSURE_NEAR(pose[hand].p[1], 0.0, kTol);
  ENSURE_NEAR(pose[hand].p[2], 0.05, kTol);
  const scJoint *J = &m->joint[sc_model_joint_index(m, "shoulder")];
  ENSURE(J->type == SC_JOINT_REVOLUTE && J->has_limits);
  ENSURE_NEAR(J->axis[1], 1.0, kTol); // "0 2 0" normalised
  ENSURE_NEAR(J->lower, -1.0, kTol);
  ENSURE_NEAR(J->upper, 1.0, kTol);
  ENSURE_NEAR(J->effort, 10.0, kTol);
  ENSURE_NEAR(J->velocity, 2.0, kTol);
  ENSURE_NEAR(J->damping, 0.5, kTol);
  ENSURE_NEAR(J->friction, 0.1, kTol);
  ENSURE(J->parent == 0 && J->child == arm && J->sid == -1);
  // bushing from the world to the hand at the hand's origin: frame2 is at
  // the hand's origin, turned back by the pitch
  ENSURE(m->nbushing == 1);
  const scBushing *b = &m->bushing[0];
  ENSURE(b->link1 == -1 && b->link2 == hand);
  ENSURE_NEAR(b->frame1.p[0], 0.5, kTol);
  for (int i = 0; i < 3; ++i) ENSURE_NEAR(b->frame2.p[i], 0.0, 1e-12);
  double back[4] = {kHalfSqrt2, 0, -kHalfSqrt2, 0};
  ENSURE(quat_dist(b->frame2.q, back) < 1e-12);
  ENSURE_NEAR(b->channel[0].curve.k, 1e5, 0.0);
  ENSURE_NEAR(b->channel[2].loss, 0.2, 0.0);
  ENSURE_NEAR(b->channel[3].curve.k, 500.0, 0.0);
  ENSURE_NEAR(b->channel[5].omega2, 0.5, 0.0);
  ENSURE_NEAR(b->channel[1].omega2, 1.0, 0.0); // default = omega1
  sc_model_free(m);
}

static void test_merge_geometry_and_meshes(void) {
  scModel *m = load_good("merge.urdf", SIDCAR_URDF_GOOD_DIR "/packages");
  ENSURE(m);
  ENSURE(m->nvisual == 4 && m->ncollision == 2);
  ENSURE(m->ndiag == 0);
  int payload = sc_model_link_index(m, "payload");
  const scLink *P = &m->link[payload];
  ENSURE(P->visual_count == 1 && P->collision_count == 1);
  const scGeom *v = &m->visual[P->visual_first];
  ENSURE(v->type == SC_GEOM_MESH && v->link == payload);
  ENSURE(strcmp(v->mesh_uri, "meshes/plate.stl") == 0);
  ENSURE(v->mesh_path && strstr(v->mesh_path, "good/meshes/plate.stl"));
  ENSURE_NEAR(v->size[0], 0.001, 0.0);
  ENSURE_NEAR(v->origin.p[1], 0.5, 0.0);
  ENSURE(v->rgba[0] == 1.0 && v->rgba[1] == 0.0); // inline red
  const scGeom *c = &m->collision[P->collision_first];
  ENSURE(c->mesh_path &&
         strstr(c->mesh_path, "sidcar_test_parts/meshes/bracket.stl"));
  const scGeom *base_vis = &m->visual[m->link[0].visual_first];
  ENSURE(base_vis->type == SC_GEOM_BOX && base_vis->size[0] == 0.4);
  ENSURE_NEAR(base_vis->rgba[2], 0.65, 0.0); // robot-level "steel"
  int arm = sc_model_link_index(m, "arm");
  const scGeom *arm_vis = &m->visual[m->link[arm].visual_first];
  ENSURE(arm_vis->type == SC_GEOM_CYLINDER);
  ENSURE(arm_vis->size[0] == 0.02 && arm_vis->size[1] == 0.5);
  ENSURE(arm_vis->rgba[0] == 1.0 && arm_vis->rgba[1] == 0.0); // "red" by name
  ENSURE(arm_vis->line > 0 && arm_vis->line > m->link[arm].line);
  sc_model_free(m);
  // without the package path the collision mesh is missing: blocks a run
  m = load_good("merge.urdf", "");
  ENSURE(m);
  ENSURE(m->ndiag == 1 && m->diag[0].blocks_run);
  ENSURE(strstr(m->diag[0].message, "bracket.stl"));
  scError err = {{0}};
  ENSURE(sc_model_blocks_run(m, &err));
  ENSURE(strstr(err.message, "merge.urdf:"));
  sc_model_free(m);
}

static void test_engine_rig_elements(void) {
  scModel *m = load_good("engine_rig.urdf", NULL);
  ENSURE(m);
  ENSURE(sc_model_root_is_world(m) && m->body[0].is_world);
  ENSURE(m->link[sc_model_link_index(m, "bedplate")].body == 0);
  ENSURE(sc_model_dof(m) == 6 + 5 - 3 - 5);
  ENSURE(m->nsid == 2 && m->nbushing == 3 && m->nloop == 2);
  ENSURE(m->ngear == 1 && m->ndrive == 1 && m->ndiag == 0);
  // crank damper: table, offset, paper scheme, omega2
  const scJointSid *s = &m->sid[0];
  ENSURE(strcmp(s->name, "crank_damper") == 0);
  ENSURE(s->joint == sc_model_joint_index(m, "crank_bearing"));
  ENSURE(m->joint[s->joint].sid == 0);
  ENSURE(s->params.curve.kind == SC_CURVE_TABLE && s->params.curve.count == 4);
  ENSURE_NEAR(s->params.curve.x[2], 0.05, 0.0);
  ENSURE_NEAR(s->params.curve.f[3], 60.0, 0.0);
  ENSURE_NEAR(s->offset, 0.01, 0.0);
  ENSURE(s->params.scheme == SC_SID_PAPER);
  ENSURE_NEAR(s->params.omega2, 0.5, 0.0);
  // piston: name defaults to the joint's; stops; fixed ks
  s = &m->sid[1];
  ENSURE(strcmp(s->name, "bore") == 0);
  ENSURE(s->params.curve.kind == SC_CURVE_LINEAR);
  ENSURE(s->params.curve.compression.enabled && s->params.curve.rebound.enabled);
  ENSURE_NEAR(s->params.curve.compression.exponent, 2.0, 0.0); // default
  ENSURE_NEAR(s->params.curve.rebound.exponent, 3.0, 0.0);
  ENSURE_NEAR(s->params.curve.rebound.coef, 2e6, 0.0);
  ENSURE(s->params.stiffness == SC_SID_FIXED);
  ENSURE_NEAR(s->params.fixed_ks, 2e4, 0.0);
  // mount_front: link1 'world' is the root link here; frame2 in the engine
  // (at z = 0.5): (0.3, 0.2, 0.4 - 0.5), same yaw
  const scBushing *b = &m->bushing[0];
  ENSURE(b->link1 == 0 && b->link2 == sc_model_link_index(m, "engine"));
  ENSURE_NEAR(b->frame2.p[0], 0.3, kTol);
  ENSURE_NEAR(b->frame2.p[1], 0.2, kTol);
  ENSURE_NEAR(b->frame2.p[2], -0.1, kTol);
  double yaw[4] = {cos(0.25), 0, 0, sin(0.25)};
  ENSURE(quat_dist(b->frame2.q, yaw) < 1e-12);
  ENSURE(b->channel[2].stiffness == SC_SID_TANGENT);
  ENSURE_NEAR(b->channel[2].curve.k, 4e5, 0.0);
  ENSURE_NEAR(b->channel[1].curve.k, 2e5, 0.0);
  // mount_side: a table shared by x y z, each channel its own copy
  b = &m->bushing[2];
  ENSURE(b->link1 == sc_model_link_index(m, "bedplate"));
  ENSURE(b->channel[0].curve.kind == SC_CURVE_TABLE);
  ENSURE(b->channel[1].curve.x != b->channel[0].curve.x);
  ENSURE_NEAR(b->channel[2].curve.f[3], 9000.0, 0.0);
  // the small end: rod pin and piston coincide at the zero configuration
  const scLoopJoint *L = &m->loop[0];
  ENSURE(L->type == SC_LOOP_SPHERICAL);
  for (int i = 0; i < 3; ++i) ENSURE_NEAR(L->frame2.p[i], 0.0, kTol);
  ENSURE_NEAR(L->frame1.p[2], 0.15, 0.0);
  ENSURE_NEAR(m->loop[1].axis[0], 1.0, 0.0);
  const scGear *g = &m->gear[0];
  ENSURE(g->joint1 == sc_model_joint_index(m, "crank_bearing"));
  ENSURE(g->joint2 == sc_model_joint_index(m, "cam_bearing"));
  ENSURE_NEAR(g->ratio, 0.5, 0.0);
  ENSURE_NEAR(g->backlash, 0.002, 0.0);
  ENSURE(m->drive[0].joint == sc_model_joint_index(m, "shaker"));
  ENSURE(strcmp(m->drive[0].name, "shaker") == 0);
  // links come in tree order: each after its parent
  for (int i = 1; i < m->nlink; ++i)
    ENSURE(m->joint[m->link[i].parent_joint].parent < i);
  sc_model_free(m);
}

// --- small models inline ------------------------------------------------------

static void test_errors_name_file_and_line(void) {
  scError err = {{0}};
  const char *xml =
      "<robot name='r'>\n"
      "  <link name='a'/>\n"
      "  <link name='b'/>\n"
      "  <joint name='j' type='continuous'>\n"
      "    <parent link='a'/><child link='b'/>\n"
      "  </joint>\n"
      "  <sidcar:sid joint='j' k='1' loss='-0.5' omega1='1'/>\n"
      "</robot>\n";
  ENSURE(load_text(xml, &err) == NULL);
  ENSURE(strstr(err.message,
                "inline.urdf:7: joint 'j': sidcar:sid: 'loss' must be >= 0"));
  // a link with two parents: an error, not a hang in urdfdom
  const char *two =
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>\n"
      "<joint name='j1' type='fixed'><parent link='a'/><child link='c'/>"
      "</joint>\n"
      "<joint name='j2' type='fixed'><parent link='b'/><child link='c'/>"
      "</joint>\n</robot>";
  ENSURE(load_text(two, &err) == NULL);
  ENSURE(strstr(err.message, "inline.urdf:3: joint 'j2': link 'c' already "
                             "has a parent joint ('j1', line 2)"));
  // the buffer need not be NUL-terminated: only len bytes count
  const char *cut = "<robot name='r'><link name='a'/></robot>GARBAGE";
  scLoadOptions opt = {""};
  scModel *m = sc_model_load_urdf_string(cut, strlen(cut) - 7, NULL, NULL,
                                         &opt, &err);
  ENSURE(m && m->nlink == 1);
  sc_model_free(m);
  ENSURE(sc_model_load_urdf("/nonexistent/x.urdf", NULL, &err) == NULL);
  ENSURE(strstr(err.message, "/nonexistent/x.urdf: cannot open"));
  sc_model_free(NULL);
}

static void test_world_and_diagnostics(void) {
  scError err = {{0}};
  // massless free root, a massless body on a hinge, a missing visual mesh:
  // diagnostics in file order, two of them blocking
  const char *xml =
      "<robot name='r'>\n"
      "  <link name='base'/>\n"
      "  <link name='wheel'>\n"
      "    <visual><geometry><mesh filename='no/such.stl'/></geometry>"
      "</visual>\n"
      "  </link>\n"
      "  <joint name='axle' type='continuous'>\n"
      "    <parent link='base'/><child link='wheel'/>\n"
      "  </joint>\n"
      "  <sidcar:bushing name='b' link1='world' link2='wheel'>\n"
      "    <channel axis='x y z rx ry rz' k='1' loss='0' omega1='0'/>\n"
      "  </sidcar:bushing>\n"
      "</robot>\n";
  scModel *m = load_text(xml, &err);
  ENSURE(m);
  ENSURE(m->ndiag == 3);
  ENSURE(strstr(m->diag[0].message, "inline.urdf:2: link 'base'"));
  ENSURE(m->diag[0].blocks_run);
  ENSURE(strstr(m->diag[1].message, "inline.urdf:3: link 'wheel'"));
  ENSURE(m->diag[1].blocks_run);
  ENSURE(strstr(m->diag[2].message, "inline.urdf:4:"));
  ENSURE(strstr(m->diag[2].message, "no/such.stl"));
  ENSURE(!m->diag[2].blocks_run);
  ENSURE(m->bushing[0].link1 == -1); // the root is not 'world'
  ENSURE(sc_model_dof(m) == 7);
  sc_model_free(m);
  // a planar joint on the world with a vertical axis can run; elsewhere not
  const char *planar =
      "<robot name='r'><link name='world'/>\n"
      "<link name='puck'><inertial><mass value='1'/><inertia ixx='1' ixy='0'"
      " ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\n"
      "<joint name='slide' type='planar'><parent link='world'/>"
      "<child link='puck'/><axis xyz='0 0 1'/></joint></robot>";
  m = load_text(planar, &err);
  ENSURE(m);
  ENSURE(m->ndiag == 0 && sc_model_dof(m) == 3);
  ENSURE(!sc_model_blocks_run(m, &err));
  sc_model_free(m);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_merge_body_mass_com_inertia, filter);
  RUN_TEST(test_merge_kinematics_and_joint, filter);
  RUN_TEST(test_merge_geometry_and_meshes, filter);
  RUN_TEST(test_engine_rig_elements, filter);
  RUN_TEST(test_errors_name_file_and_line, filter);
  RUN_TEST(test_world_and_diagnostics, filter);
  TEST_MAIN_END();
}
