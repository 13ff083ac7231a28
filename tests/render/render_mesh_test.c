// Mesh visuals, read through assimp (render/src/mesh_assimp.c): the
// warnings for missing or unreadable meshes; a mesh cube draws where a box
// primitive does, as STL, as Collada with a unit and a node transform, as
// OBJ with its .mtl colour and as glTF with its material's colour.
#include <stdlib.h>
#include <unistd.h>

#include "fixtures.h"
#include "mesh_cube.h"
#include "sidcar/render.h"
#include "test.h"

typedef struct Warnings {
  int count;
  char last[512];
} Warnings;

static void on_warning(void *user, const char *msg) {
  Warnings *w = user;
  w->count++;
  snprintf(w->last, sizeof w->last, "%s", msg);
}

static char g_dir[64];

static void write_file(const char *path, const void *data, size_t len) {
  FILE *fp = fopen(path, "wb");
  if (!fp)
    return;
  fwrite(data, 1, len, fp);
  fclose(fp);
}

static long red_pixels(const unsigned char *p, int w, int h) {
  long n = 0;
  for (long i = 0; i < (long)w * h; ++i)
    n += p[3 * i] > p[3 * i + 1] + 40 && p[3 * i] > p[3 * i + 2] + 40;
  return n;
}

// The cube as an STL mesh visual (scaled by 2 x 1 x 0.5) covers the same
// pixels as a box primitive of that size; a missing and an unreadable
// mesh are skipped with one warning each, however many frames.
static void test_mesh_visuals(void) {
  char stl[128], dae[128];
  snprintf(stl, sizeof stl, "%s/cube.stl", g_dir);
  snprintf(dae, sizeof dae, "%s/part.dae", g_dir);
  size_t len;
  unsigned char *d = binary_stl("cube", &len);
  ENSURE(d != NULL);
  write_file(stl, d, len);
  free(d);
  write_file(dae, "<COLLADA/>", 10);

  Warnings warn = {0, ""};
  scRendererDef def = sc_renderer_default_def();
  def.width = 400;
  def.height = 300;
  def.warn = on_warning;
  def.warn_user = &warn;
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  static Fixture f;
  scRenderScene s;
  scPose at = fixture_pose(0, 0, 0.5, 0, 0, 0.4);
  unsigned char *images[2];
  for (int k = 0; k < 2; ++k) {
    fixture_init(&f, "m");
    int l = fixture_link(&f, "base", at);
    scGeom *g = fixture_visual(&f, l, k ? SC_GEOM_MESH : SC_GEOM_BOX, 2, 1, 0.5,
                               fixture_identity(), 0.8, 0.1, 0.1);
    if (k)
      g->mesh_path = stl;
    s = sc_render_scene_default(&f.model, f.pose);
    s.camera.mode = SC_CAMERA_FIXED;
    const double eye[3] = {3, 2.5, 2}, target[3] = {0, 0, 0.5};
    memcpy(s.camera.eye, eye, sizeof eye);
    memcpy(s.camera.target, target, sizeof target);
    s.overlay.show_text = false;
    s.ground.shadow = false;
    ENSURE(sc_render_frame(r, &s, NULL));
    images[k] = malloc((size_t)def.width * def.height * 3);
    ENSURE(images[k] != NULL);
    memcpy(images[k], sc_renderer_pixels(r),
           (size_t)def.width * def.height * 3);
  }
  long a = red_pixels(images[0], def.width, def.height);
  long b = red_pixels(images[1], def.width, def.height);
  long differ = 0;
  for (long i = 0; i < (long)def.width * def.height; ++i) {
    bool ra = images[0][3 * i] > images[0][3 * i + 1] + 40;
    bool rb = images[1][3 * i] > images[1][3 * i + 1] + 40;
    differ += ra != rb;
  }
  free(images[0]);
  free(images[1]);
  ENSURE(a > 5000);
  ENSURE(labs(a - b) < a / 100);
  ENSURE(differ < a / 50);
  ENSURE(warn.count == 0);

  // Missing (the loader found no file) and unreadable meshes.
  fixture_init(&f, "m");
  int l = fixture_link(&f, "base", at);
  scGeom *g1 =
      fixture_visual(&f, l, SC_GEOM_MESH, 1, 1, 1, fixture_identity(), 1, 1, 1);
  g1->mesh_uri = "package://gone/meshes/body.stl";
  scGeom *g2 =
      fixture_visual(&f, l, SC_GEOM_MESH, 1, 1, 1, fixture_identity(), 1, 1, 1);
  g2->mesh_uri = "part.dae";
  g2->mesh_path = dae;
  fixture_visual(&f, l, SC_GEOM_SPHERE, 0.3, 0, 0, fixture_identity(), 1, 0, 0);
  s = sc_render_scene_default(&f.model, f.pose);
  for (int frame = 0; frame < 3; ++frame)
    ENSURE(sc_render_frame(r, &s, NULL));
  sc_renderer_free(r);
  ENSURE(warn.count == 2);
  ENSURE(strstr(warn.last, "part.dae: not read: ") != NULL);
  ENSURE(strstr(warn.last, "link 'base'") != NULL);
  unlink(stl);
  unlink(dae);
}

// --- the cube in other formats ------------------------------------------------

static char *append(char *buf, size_t *len, size_t cap, const char *text) {
  size_t n = strlen(text);
  if (*len + n < cap) {
    memcpy(buf + *len, text, n + 1);
    *len += n;
  }
  return buf;
}

// Collada, in centimetres (<unit meter="0.01">): the cube of 100 cm, its
// vertices 100 cm off along x and its node's <translate> bringing it back:
// drawn as the 1 m cube at the origin only if both the unit and the node
// transform apply. No material: the URDF's colour.
static void write_collada(const char *path) {
  float tri[12][9];
  int n = cube_triangles(tri);
  static char doc[16384];
  size_t len = 0;
  doc[0] = 0;
  append(doc, &len, sizeof doc,
         "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/"
         "2005/11/COLLADASchema\" version=\"1.4.1\">\n<asset><unit "
         "name=\"centimeter\" meter=\"0.01\"/><up_axis>Z_UP</up_axis>"
         "</asset>\n<library_geometries><geometry id=\"g\"><mesh>\n"
         "<source id=\"p\"><float_array id=\"pa\" count=\"108\">");
  char num[64];
  for (int t = 0; t < n; ++t)
    for (int i = 0; i < 9; ++i) {
      double x = 100.0 * tri[t][i] - (i % 3 == 0 ? 100.0 : 0.0);
      snprintf(num, sizeof num, "%g ", x);
      append(doc, &len, sizeof doc, num);
    }
  append(doc, &len, sizeof doc,
         "</float_array><technique_common><accessor source=\"#pa\" "
         "count=\"36\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
         "<param name=\"Y\" type=\"float\"/><param name=\"Z\" "
         "type=\"float\"/></accessor></technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/>"
         "</vertices>\n<triangles count=\"12\"><input semantic=\"VERTEX\" "
         "source=\"#v\" offset=\"0\"/><p>");
  for (int k = 0; k < 36; ++k) {
    snprintf(num, sizeof num, "%d ", k);
    append(doc, &len, sizeof doc, num);
  }
  append(doc, &len, sizeof doc,
         "</p></triangles>\n</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">"
         "<translate>100 0 0</translate><instance_geometry url=\"#g\"/>"
         "</node></visual_scene></library_visual_scenes>\n<scene>"
         "<instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n");
  write_file(path, doc, len);
}

// OBJ with its material library: Kd red, whatever the URDF says.
static void write_obj(const char *path, const char *mtl_path) {
  float tri[12][9];
  int n = cube_triangles(tri);
  static char doc[8192];
  size_t len = 0;
  doc[0] = 0;
  const char *mtl_name = strrchr(mtl_path, '/') + 1;
  char line[128];
  snprintf(line, sizeof line, "mtllib %s\nusemtl paint\n", mtl_name);
  append(doc, &len, sizeof doc, line);
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      snprintf(line, sizeof line, "v %g %g %g\n", tri[t][3 * k],
               tri[t][3 * k + 1], tri[t][3 * k + 2]);
      append(doc, &len, sizeof doc, line);
    }
  for (int t = 0; t < n; ++t) {
    snprintf(line, sizeof line, "f %d %d %d\n", 3 * t + 1, 3 * t + 2,
             3 * t + 3);
    append(doc, &len, sizeof doc, line);
  }
  write_file(path, doc, len);
  const char *mtl = "newmtl paint\nKd 0.8 0.1 0.1\n";
  write_file(mtl_path, mtl, strlen(mtl));
}

static void base64(const unsigned char *in, size_t n, char *out) {
  static const char k[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  size_t o = 0;
  for (size_t i = 0; i < n; i += 3) {
    unsigned v = (unsigned)in[i] << 16;
    if (i + 1 < n)
      v |= (unsigned)in[i + 1] << 8;
    if (i + 2 < n)
      v |= in[i + 2];
    out[o++] = k[(v >> 18) & 63];
    out[o++] = k[(v >> 12) & 63];
    out[o++] = i + 1 < n ? k[(v >> 6) & 63] : '=';
    out[o++] = i + 2 < n ? k[v & 63] : '=';
  }
  out[o] = 0;
}

// glTF 2.0 with the vertices in a data: buffer and a red base colour.
static void write_gltf(const char *path) {
  float tri[12][9];
  cube_triangles(tri);
  unsigned char bytes[sizeof tri];
  memcpy(bytes, tri, sizeof tri); // little-endian floats, as glTF's
  static char b64[2 * sizeof tri], doc[4096];
  base64(bytes, sizeof bytes, b64);
  int len = snprintf(
      doc, sizeof doc,
      "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":"
      "[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{"
      "\"attributes\":{\"POSITION\":0},\"material\":0}]}],\"materials\":[{"
      "\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.8,0.1,0.1,1]}}],"
      "\"buffers\":[{\"byteLength\":%zu,\"uri\":\"data:application/"
      "octet-stream;base64,%s\"}],\"bufferViews\":[{\"buffer\":0,"
      "\"byteLength\":%zu}],\"accessors\":[{\"bufferView\":0,"
      "\"componentType\":5126,\"count\":36,\"type\":\"VEC3\",\"min\":[-0.5,"
      "-0.5,-0.5],\"max\":[0.5,0.5,0.5]}]}\n",
      sizeof bytes, b64, sizeof bytes);
  write_file(path, doc, (size_t)len);
}

// The box of 2 x 1 x 0.5 m drawn as a primitive in red, then as each mesh
// file's cube scaled by (2, 1, 0.5): the red pixels are the same within
// 1 %. The OBJ and the glTF get a green URDF colour, so that their red is
// the file's own.
static void test_mesh_formats(void) {
  char dae[128], obj[128], mtl[128], gltf[128];
  snprintf(dae, sizeof dae, "%s/cube.dae", g_dir);
  snprintf(obj, sizeof obj, "%s/cube.obj", g_dir);
  snprintf(mtl, sizeof mtl, "%s/cube.mtl", g_dir);
  snprintf(gltf, sizeof gltf, "%s/cube.gltf", g_dir);
  write_collada(dae);
  write_obj(obj, mtl);
  write_gltf(gltf);
  Warnings warn = {0, ""};
  scRendererDef def = sc_renderer_default_def();
  def.width = 400;
  def.height = 300;
  def.warn = on_warning;
  def.warn_user = &warn;
  scRenderer *r = sc_renderer_create(&def, NULL);
  ENSURE(r != NULL);
  const char *files[4] = {NULL, dae, obj, gltf};
  long red[4];
  unsigned char *box = malloc((size_t)def.width * def.height * 3);
  ENSURE(box != NULL);
  static Fixture f;
  scPose at = fixture_pose(0, 0, 0.5, 0, 0, 0.4);
  for (int k = 0; k < 4; ++k) {
    fixture_init(&f, "m");
    int l = fixture_link(&f, "base", at);
    bool urdf_red = k < 2;
    scGeom *g = fixture_visual(&f, l, files[k] ? SC_GEOM_MESH : SC_GEOM_BOX, 2,
                               1, 0.5, fixture_identity(), urdf_red ? 0.8 : 0.1,
                               urdf_red ? 0.1 : 0.8, 0.1);
    g->mesh_path = (char *)files[k];
    scRenderScene s = sc_render_scene_default(&f.model, f.pose);
    s.camera.mode = SC_CAMERA_FIXED;
    const double eye[3] = {3, 2.5, 2}, target[3] = {0, 0, 0.5};
    memcpy(s.camera.eye, eye, sizeof eye);
    memcpy(s.camera.target, target, sizeof target);
    s.overlay.show_text = false;
    s.ground.shadow = false;
    ENSURE(sc_render_frame(r, &s, NULL));
    ENSURE(sc_renderer_drawn(r) == 1);
    const unsigned char *p = sc_renderer_pixels(r);
    red[k] = red_pixels(p, def.width, def.height);
    if (k == 0) {
      memcpy(box, p, (size_t)def.width * def.height * 3);
      continue;
    }
    long differ = 0;
    for (long i = 0; i < (long)def.width * def.height; ++i) {
      bool ra = box[3 * i] > box[3 * i + 1] + 40;
      bool rb = p[3 * i] > p[3 * i + 1] + 40;
      differ += ra != rb;
    }
    fprintf(stderr, "%s: %ld red px (the box %ld), %ld differ\n", files[k],
            red[k], red[0], differ);
    ENSURE(labs(red[k] - red[0]) < red[0] / 100);
    ENSURE(differ < red[0] / 50);
  }
  ENSURE(red[0] > 5000);
  if (warn.count)
    fprintf(stderr, "warning: %s\n", warn.last);
  ENSURE(warn.count == 0);
  free(box);
  sc_renderer_free(r);
  unlink(dae);
  unlink(obj);
  unlink(mtl);
  unlink(gltf);
}

int main(int argc, char **argv) {
  unsetenv("DISPLAY");
  const char *filter = argc > 1 ? argv[1] : NULL;
  snprintf(g_dir, sizeof g_dir, "/tmp/sidcar-mesh-XXXXXX");
  if (!mkdtemp(g_dir)) {
    perror("mkdtemp");
    return 1;
  }
  RUN_TEST(test_mesh_visuals, filter);
  RUN_TEST(test_mesh_formats, filter);
  rmdir(g_dir);
  TEST_MAIN_END();
}
