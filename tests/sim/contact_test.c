// Contacts with the ground plane: a box comes to rest on it, holds on a
// slope steeper than nothing but gentler than its friction, and slides down
// a slope steeper than its friction with a = g (sin a - mu cos a).
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "sidcar/sim.h"
#include "../test.h"

// A 10 kg, 0.2 m cube whose bottom starts 0.2 m above the ground.
static const char kBox[] =
    "<robot name='box'>"
    " <link name='box'>"
    "  <inertial><origin xyz='0 0 0.3'/><mass value='10'/>"
    "   <inertia ixx='0.0667' ixy='0' ixz='0' iyy='0.0667' iyz='0' izz='0.0667'/>"
    "  </inertial>"
    "  <collision><origin xyz='0 0 0.3'/><geometry><box size='0.2 0.2 0.2'/>"
    "  </geometry></collision>"
    " </link>"
    "</robot>";

static scSim *make(scModel **m, double slope, double mu) {
  scError err = {{0}};
  *m = sc_model_load_urdf_string(kBox, sizeof kBox - 1, "box.urdf", NULL,
                                 NULL, &err);
  if (!*m) {
    fprintf(stderr, "%s\n", err.message);
    return NULL;
  }
  scSimOptions o = sc_sim_default_options();
  o.dt = 1e-3;
  o.ground = true;
  o.slope_rad = slope;
  o.contact_mu = mu;
  scSim *s = sc_sim_create(*m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static void test_box_rests_on_the_ground(void) {
  scModel *m;
  scSim *s = make(&m, 0.0, 1.0);
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_settle(s, &err));
  double p[3];
  sc_sim_body_motion(s, 0, p, NULL, NULL);
  // Centre at half the edge, less the contact compression m g / (n k).
  double sink = 10.0 * 9.81 / (sc_sim_contact_count(s) * 1e7);
  printf("  rests at z = %.6f m on %d contacts (expected 0.1 - %.2g)\n", p[2],
         sc_sim_contact_count(s), sink);
  ENSURE(sc_sim_contact_count(s) >= 3);
  ENSURE_NEAR(p[2], 0.1 - sink, 2e-6);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_box_holds_on_a_gentle_slope(void) {
  scModel *m;
  scSim *s = make(&m, atan(0.2), 1.0); // 20 % grade, mu = 1 > 0.2
  ENSURE(s);
  scError err = {{0}};
  ENSURE(sc_sim_settle(s, &err));
  double p0[3], p1[3];
  sc_sim_body_motion(s, 0, p0, NULL, NULL);
  for (int i = 0; i < 2000; ++i) ENSURE(sc_sim_step(s, &err));
  sc_sim_body_motion(s, 0, p1, NULL, NULL);
  ENSURE(fabs(p1[0] - p0[0]) < 1e-6);
  sc_sim_destroy(s);
  sc_model_free(m);
}

static void test_box_slides_down_a_steep_slope(void) {
  const double a = atan(0.2), mu = 0.1, g = 9.81;
  scModel *m;
  scSim *s = make(&m, a, mu);
  ENSURE(s);
  scError err = {{0}};
  // Land on the slope first (the drop), then measure over 1 s of sliding.
  for (int i = 0; i < 500; ++i) ENSURE(sc_sim_step(s, &err));
  double v0[3], v1[3];
  sc_sim_body_motion(s, 0, NULL, v0, NULL);
  for (int i = 0; i < 1000; ++i) ENSURE(sc_sim_step(s, &err));
  sc_sim_body_motion(s, 0, NULL, v1, NULL);
  // Down the slope is -x (the road rises towards +x).
  double dir[3] = {-cos(a), 0.0, -sin(a)};
  double dv = (v1[0] - v0[0]) * dir[0] + (v1[2] - v0[2]) * dir[2];
  double expect = g * (sin(a) - mu * cos(a));
  printf("  slides with %.4f m/s^2 (g (sin a - mu cos a) = %.4f)\n", dv / 1.0,
         expect);
  ENSURE_REL(dv / 1.0, expect, 0.02);
  sc_sim_destroy(s);
  sc_model_free(m);
}

// The same cube as a collision mesh (an ASCII STL of 12 triangles, scale
// 0.2): an ODE trimesh on the ground rests where the box does.
static void test_mesh_cube_rests_like_the_box(void) {
  char dir[] = "/tmp/sidcar-contact-XXXXXX";
  ENSURE(mkdtemp(dir));
  char stl[256];
  snprintf(stl, sizeof stl, "%s/cube.stl", dir);
  FILE *fp = fopen(stl, "w");
  ENSURE(fp);
  // Unit cube centred at the origin: two triangles per face.
  static const int face[6][4][3] = {
      {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}},
      {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},
      {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}},
      {{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}},
      {{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}},
      {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}};
  fprintf(fp, "solid cube\n");
  for (int f = 0; f < 6; ++f) {
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (int t = 0; t < 2; ++t) {
      fprintf(fp, " facet normal 0 0 0\n  outer loop\n");
      for (int k = 0; k < 3; ++k) {
        const int *p = face[f][tri[t][k]];
        fprintf(fp, "   vertex %g %g %g\n", 0.5 * p[0], 0.5 * p[1], 0.5 * p[2]);
      }
      fprintf(fp, "  endloop\n endfacet\n");
    }
  }
  fprintf(fp, "endsolid cube\n");
  fclose(fp);
  static const char urdf[] =
      "<robot name='mesh_box'>"
      " <link name='box'>"
      "  <inertial><origin xyz='0 0 0.3'/><mass value='10'/>"
      "   <inertia ixx='0.0667' ixy='0' ixz='0' iyy='0.0667' iyz='0' izz='0.0667'/>"
      "  </inertial>"
      "  <collision><origin xyz='0 0 0.3'/><geometry>"
      "   <mesh filename='cube.stl' scale='0.2 0.2 0.2'/></geometry></collision>"
      " </link>"
      "</robot>";
  scError err = {{0}};
  scModel *m = sc_model_load_urdf_string(urdf, sizeof urdf - 1, "mesh_box.urdf",
                                         dir, NULL, &err);
  if (!m) fprintf(stderr, "%s\n", err.message);
  ENSURE(m);
  scSimOptions o = sc_sim_default_options();
  o.dt = 1e-3;
  o.ground = true;
  scSim *s = sc_sim_create(m, &o, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  ENSURE(s);
  ENSURE(sc_sim_settle(s, &err));
  double p[3];
  sc_sim_body_motion(s, 0, p, NULL, NULL);
  int n = sc_sim_contact_count(s);
  printf("  mesh cube rests at z = %.6f m on %d contacts\n", p[2], n);
  ENSURE(n >= 3);
  ENSURE_NEAR(p[2], 0.1 - 10.0 * 9.81 / (n * 1e7), 1e-5);
  sc_sim_destroy(s);
  sc_model_free(m);
  remove(stl);
  rmdir(dir);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_box_rests_on_the_ground, filter);
  RUN_TEST(test_box_holds_on_a_gentle_slope, filter);
  RUN_TEST(test_box_slides_down_a_steep_slope, filter);
  RUN_TEST(test_mesh_cube_rests_like_the_box, filter);
  TEST_MAIN_END();
}
