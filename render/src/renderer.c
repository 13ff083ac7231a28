// The renderer: an OSMesa context (Mesa's llvmpipe, no display, no GPU)
// drawing with legacy fixed-function OpenGL: the model's visuals lit by a
// key and a fill light, the ground with its grid (a small fragment
// shader), the planar shadow, force arrows; anti-aliased by fxaa.c or by
// supersampling and a box filter; the text overlay drawn into the final
// image (docs/render.md).
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "render_internal.h"

enum {
  kMinSize = 16,
  kMaxSize = 8192,
  kMaxSupersample = 4,
  kConeSegments = 16,
  kLevels = 4, // levels of detail of the curved primitives
};

// Segments around a cylinder and a sphere at each level of detail; a
// visual gets the coarsest level whose polygon lies within kSagittaPx of
// the true outline on the image (curved primitives are most of a scene's
// triangles, and llvmpipe's cost is much per triangle: edges of at most
// 6 px instead cost its threads 0.4 ms more a car frame, for outlines
// closer than a twentieth of a pixel on the wheels).
static const int kRoundSegments[kLevels] = {12, 24, 48, 96};
static const double kSagittaPx = 1.0 / 3.0;

// The look: colours [0..1] and lights. Light directions point towards the
// light, in the world frame; the key light casts the shadows.
static const GLfloat kBackground[4] = {0.80f, 0.84f, 0.88f, 1.0f};
static const double kDefaultColour[4] = {0.72, 0.72, 0.74, 1.0};
static const double kArrowColour[4] = {1.0, 0.55, 0.05, 1.0};
// Force arrows' shaft and head radii, as fractions of the model's radius.
static const double kArrowShaft = 0.008, kArrowHead = 0.022;
// The key light comes from above the default camera's side (azimuth 60
// deg), the fill from its right, so that the faces in view differ.
static const double kKeyDir[3] = {0.45, 0.55, 1.0};
static const double kFillDir[3] = {0.8, -0.45, 0.3};
static const GLfloat kKeyDiffuse[4] = {0.70f, 0.70f, 0.68f, 1.0f};
static const GLfloat kFillDiffuse[4] = {0.28f, 0.29f, 0.32f, 1.0f};
static const GLfloat kAmbient[4] = {0.30f, 0.30f, 0.32f, 1.0f};
static const GLfloat kSpecular[4] = {0.22f, 0.22f, 0.22f, 1.0f};
static const GLfloat kShininess = 24.0f;
static const GLfloat kShadowAlpha = 0.30f;
// Where the scene's depths start in the depth buffer (the arrows' before).
static const GLclampd kSceneDepth = 0.5;

typedef struct GpuMesh {
  GLuint vbo;
  GLsizei nvert;
  GLsizei stride;      // floats a vertex: 6 (position, normal) or
                       // SC_RENDER_MESH_STRIDE (and a colour)
  GLsizei ncoloured;   // the first ncoloured vertices have their own colour
  double lo[3], hi[3]; // bounding box in the mesh frame
} GpuMesh;

typedef struct MeshEntry {
  char *path;
  bool ok;
  GpuMesh gpu;
} MeshEntry;

struct scRenderer {
  scRendererDef def;
  int rw, rh; // drawing size: size * supersample
  OSMesaContext ctx;
  unsigned char *buffer; // rw * rh * 4, RGBA, bottom row first
  // OpenGL's framebuffer: the part of buffer it covers, {x, y, w, h}
  // [px] from the bottom-left (fit_framebuffer)
  int fb[4];
  int made_fb[4]; // the framebuffer last made current (w 0: none)
  scRenderDrawing own; // sc_render_frame's: the buffer itself, no copy
  unsigned char *pixels; // width * height * 3, RGB, top row first
  unsigned char *luma;   // fxaa's scratch
  unsigned char *layer;  // fxaa's: OpenGL's drawing over the CPU's ground
  GpuMesh box, cone;
  GpuMesh cylinder[kLevels], sphere[kLevels]; // coarse to fine
  GLuint ground_prog;
  MeshEntry *mesh;
  int nmesh, capmesh;
  char **warned; // messages given, so that each is given once
  int nwarned, capwarned;
  int drawn; // visuals drawn by the last frame
};

// One visual ready to draw: its mesh, world matrix and colour.
typedef struct Item {
  const GpuMesh *mesh;
  double m[16];
  double rgba[4];
  double depth;  // squared distance from the eye, for transparent ones
  int round;     // 0: not round; 1: cylinder; 2: sphere (level of detail)
  double radius; // of a round one [m]
  bool closed;   // a primitive: back faces can be culled
  // a box: each face lit in one colour (directional lights, a viewer at
  // infinity), so drawn flat: the same pixels, llvmpipe's fill cheaper
  // (its thread -0.24 ms a car frame, the body's boxes being large)
  bool flat;
} Item;

scRendererDef sc_renderer_default_def(void) {
  scRendererDef d;
  memset(&d, 0, sizeof d);
  d.width = 1280;
  d.height = 720;
  d.supersample = 1;
  d.fxaa = true;
  d.warn_unresolved = true;
  return d;
}

int sc_renderer_width(const scRenderer *r) { return r->def.width; }
int sc_renderer_drawn(const scRenderer *r) { return r->drawn; }
int sc_renderer_height(const scRenderer *r) { return r->def.height; }
const unsigned char *sc_renderer_pixels(const scRenderer *r) {
  return r->pixels;
}

static bool make_current(scRenderer *r, scError *err) {
  const int *fb = r->fb;
  // Made current again only when needed: OSMesa validates and clears
  // state each time (0.27 ms of the render thread a car frame).
  if (OSMesaGetCurrentContext() == r->ctx &&
      memcmp(r->made_fb, fb, sizeof r->made_fb) == 0)
    return true;
  unsigned char *at = r->buffer + ((size_t)fb[1] * r->rw + fb[0]) * 4;
  if (!OSMesaMakeCurrent(r->ctx, at, GL_UNSIGNED_BYTE, fb[2], fb[3])) {
    sc_error_set(err,
                 "render: OSMesa cannot make its context current at "
                 "%d x %d",
                 fb[2], fb[3]);
    return false;
  }
  // OSMesa copies its framebuffer out into rows of the whole image's
  OSMesaPixelStore(OSMESA_ROW_LENGTH, fb[2] < r->rw ? r->rw : 0);
  memcpy(r->made_fb, fb, sizeof r->made_fb);
  return true;
}

// A framebuffer size along one axis for `need` pixels of drawing out of
// `full`: the current one while it holds them and is not much larger (a
// new size makes llvmpipe allocate its buffers anew), else `need` and a
// margin rounded up to 32 pixels, so that a model moving on the screen
// changes it seldom.
static int framebuffer_size(int need, int current, int full) {
  if (need <= current && current - need < 96)
    return current;
  int size = (need + 24 + 31) / 32 * 32;
  return size < full ? size : full;
}

// With `part` (the ground the CPU's, at the image's size) OpenGL draws
// only where the frame's drawing lies (rect: image pixels, top row first),
// else into the whole buffer: llvmpipe clears, draws and copies out only
// that part of the buffer, and the ground's kernel composites the ground
// there and draws it alone elsewhere. The viewport stays the whole
// image's, shifted (pixel for pixel the same rasterisation but for
// rounding).
static bool fit_framebuffer(scRenderer *r, bool part, const int rect[4],
                            scError *err) {
  int fb[4] = {0, 0, r->rw, r->rh};
  if (part) {
    int x0 = rect[0], x1 = rect[2];
    int y0 = r->rh - rect[3], y1 = r->rh - rect[1]; // from the bottom
    fb[2] = framebuffer_size(x1 - x0, r->fb[2], r->rw);
    fb[3] = framebuffer_size(y1 - y0, r->fb[3], r->rh);
    // where it is, while the drawing stays inside: a framebuffer moved is
    // OSMesa's to make current again (0.27 ms of the render thread)
    bool inside = fb[2] == r->fb[2] && fb[3] == r->fb[3] && x0 >= r->fb[0] &&
                  x1 <= r->fb[0] + fb[2] && y0 >= r->fb[1] &&
                  y1 <= r->fb[1] + fb[3];
    if (inside) {
      fb[0] = r->fb[0];
      fb[1] = r->fb[1];
    } else {
      // the drawing in its middle, so that it may move either way
      int cx = x0 - (fb[2] - (x1 - x0)) / 2, cy = y0 - (fb[3] - (y1 - y0)) / 2;
      fb[0] = cx < r->rw - fb[2] ? (cx > 0 ? cx : 0) : r->rw - fb[2];
      fb[1] = cy < r->rh - fb[3] ? (cy > 0 ? cy : 0) : r->rh - fb[3];
    }
  }
  if (memcmp(fb, r->fb, sizeof fb) != 0) {
    memcpy(r->fb, fb, sizeof fb);
    if (!make_current(r, err))
      return false;
  }
  glViewport(-r->fb[0], -r->fb[1], r->rw, r->rh);
  return true;
}

static void warn_once(scRenderer *r, const char *msg) {
  if (!r->def.warn)
    return;
  for (int i = 0; i < r->nwarned; ++i)
    if (strcmp(r->warned[i], msg) == 0)
      return;
  if (r->nwarned == r->capwarned) {
    int cap = r->capwarned ? 2 * r->capwarned : 16;
    char **w = realloc(r->warned, (size_t)cap * sizeof *w);
    if (!w)
      return;
    r->warned = w;
    r->capwarned = cap;
  }
  char *copy = malloc(strlen(msg) + 1);
  if (!copy)
    return;
  strcpy(copy, msg);
  r->warned[r->nwarned++] = copy;
  r->def.warn(r->def.warn_user, msg);
}

static bool upload(const scTriMesh *m, GpuMesh *g) {
  memset(g, 0, sizeof *g);
  glGenBuffers(1, &g->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(m->ntri * 18 * sizeof(float)),
               m->vn, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  g->nvert = (GLsizei)(m->ntri * 3);
  g->stride = 6;
  memcpy(g->lo, m->lo, sizeof g->lo);
  memcpy(g->hi, m->hi, sizeof g->hi);
  return glGetError() == GL_NO_ERROR;
}

// A mesh file's triangles, with their colours.
static bool upload_file_mesh(const scRenderMesh *m, GpuMesh *g) {
  memset(g, 0, sizeof *g);
  if (m->nvert > (size_t)0x7fffffff / SC_RENDER_MESH_STRIDE)
    return false;
  glGenBuffers(1, &g->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  glBufferData(GL_ARRAY_BUFFER,
               (GLsizeiptr)(m->nvert * SC_RENDER_MESH_STRIDE * sizeof(float)),
               m->vert, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  g->nvert = (GLsizei)m->nvert;
  g->stride = SC_RENDER_MESH_STRIDE;
  g->ncoloured = (GLsizei)m->ncoloured;
  memcpy(g->lo, m->lo, sizeof g->lo);
  memcpy(g->hi, m->hi, sizeof g->hi);
  return glGetError() == GL_NO_ERROR;
}

static bool upload_shape(bool made, scTriMesh *m, GpuMesh *g) {
  bool ok = made && upload(m, g);
  sc_mesh_free(m);
  return ok;
}

// The ground's fragment shader: a checker of grid cells with lines on the
// cell borders, computed per pixel (llvmpipe samples textures slowly: a
// mipmapped grid texture cost 10 ms a frame, this about 2). Lines and
// checker fade to their mean where the cells shrink below a few pixels, so
// that the distance does not alias; the fog is the fixed-function one's.
static const char *const kGroundVertex =
    "#version 120\n"
    "varying vec2 cell;\n"
    "varying float depth;\n"
    "void main() {\n"
    "  cell = gl_MultiTexCoord0.xy;\n"
    "  depth = -(gl_ModelViewMatrix * gl_Vertex).z;\n"
    "  gl_Position = ftransform();\n"
    "}\n";
static const char *const kGroundFragment =
    "#version 120\n"
    "varying vec2 cell;\n"
    "varying float depth;\n"
    "uniform vec3 light_cell, dark_cell, line_colour, fog_colour;\n"
    "uniform float line_half, fog_start, fog_end;\n"
    "void main() {\n"
    "  vec2 w = fwidth(cell);\n"
    "  vec2 d = abs(fract(cell + 0.5) - 0.5);\n"
    "  vec2 on = 1.0 - smoothstep(vec2(line_half) - 0.5 * w,\n"
    "                             vec2(line_half) + 0.5 * w, d);\n"
    "  float line = max(on.x, on.y);\n"
    "  vec2 k = floor(cell);\n"
    "  float odd = mod(k.x + k.y, 2.0);\n"
    "  vec3 c = mix(mix(light_cell, dark_cell, odd), line_colour, line);\n"
    "  vec3 mean = mix(0.5 * (light_cell + dark_cell), line_colour,\n"
    "                  4.0 * line_half);\n"
    "  c = mix(c, mean, clamp(3.0 * max(w.x, w.y) - 0.5, 0.0, 1.0));\n"
    "  float f = clamp((fog_end - depth) / (fog_end - fog_start), 0.0, 1.0);\n"
    "  gl_FragColor = vec4(mix(fog_colour, c, f), 1.0);\n"
    "}\n";

static GLuint compile(GLenum type, const char *src) {
  GLuint sh = glCreateShader(type);
  glShaderSource(sh, 1, &src, NULL);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    glDeleteShader(sh);
    return 0;
  }
  return sh;
}

static bool make_ground_program(scRenderer *r) {
  GLuint vs = compile(GL_VERTEX_SHADER, kGroundVertex);
  GLuint fs = compile(GL_FRAGMENT_SHADER, kGroundFragment);
  if (!vs || !fs)
    return false;
  r->ground_prog = glCreateProgram();
  glAttachShader(r->ground_prog, vs);
  glAttachShader(r->ground_prog, fs);
  glLinkProgram(r->ground_prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(r->ground_prog, GL_LINK_STATUS, &ok);
  return ok != 0;
}

// LP_NUM_THREADS for llvmpipe, unless the environment has it: Mesa reads
// it when it makes its screen, at the first context of the process.
void sc_renderer_set_raster_threads(const scRendererDef *def) {
  int n = def->raster_threads;
  if (getenv("LP_NUM_THREADS"))
    return;
  if (n == 0) {
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    n = cores > 1 ? (int)(cores - 1) : 1;
  }
  char text[16];
  snprintf(text, sizeof text, "%d", n);
  setenv("LP_NUM_THREADS", text, 0);
}

scRenderer *sc_renderer_create(const scRendererDef *def, scError *err) {
  if (def->width < kMinSize || def->width > kMaxSize ||
      def->height < kMinSize || def->height > kMaxSize) {
    sc_error_set(err,
                 "render: image size %d x %d is out of range (%d to %d "
                 "pixels a side)",
                 def->width, def->height, kMinSize, kMaxSize);
    return NULL;
  }
  if (def->supersample < 1 || def->supersample > kMaxSupersample) {
    sc_error_set(err, "render: supersample %d is out of range (1 to %d)",
                 def->supersample, kMaxSupersample);
    return NULL;
  }
  if (def->raster_threads < 0 || def->raster_threads > 256) {
    sc_error_set(err, "render: raster_threads %d is out of range (0 to 256)",
                 def->raster_threads);
    return NULL;
  }
  sc_renderer_set_raster_threads(def);
  scRenderer *r = calloc(1, sizeof *r);
  if (!r) {
    sc_error_set(err, "render: out of memory");
    return NULL;
  }
  r->def = *def;
  r->rw = def->width * def->supersample;
  r->rh = def->height * def->supersample;
  r->fb[2] = r->rw;
  r->fb[3] = r->rh;
  // RGBA: Mesa 22's OSMESA_RGB still stores 4 bytes a pixel (the frame
  // comes out striped), so the conversion to RGB is ours (downsample).
  r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
  if (!r->ctx) {
    sc_error_set(err, "render: OSMesa cannot create a context");
    free(r);
    return NULL;
  }
  GLint maxw = 0, maxh = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &maxw);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &maxh);
  if ((maxw > 0 && r->rw > maxw) || (maxh > 0 && r->rh > maxh)) {
    sc_error_set(err,
                 "render: %d x %d (size x supersample) is larger than "
                 "OSMesa's %d x %d",
                 r->rw, r->rh, maxw, maxh);
    OSMesaDestroyContext(r->ctx);
    free(r);
    return NULL;
  }
  r->buffer = malloc((size_t)r->rw * r->rh * 4);
  r->pixels = calloc((size_t)def->width * def->height, 3);
  if (def->fxaa) {
    r->luma = malloc((size_t)def->width * def->height);
    r->layer = malloc((size_t)def->width * def->height);
  }
  if (!r->buffer || !r->pixels || (def->fxaa && (!r->luma || !r->layer))) {
    sc_error_set(err, "render: out of memory for a %d x %d image", r->rw,
                 r->rh);
    sc_renderer_free(r);
    return NULL;
  }
  r->own.width = def->width;
  r->own.height = def->height;
  r->own.supersample = def->supersample;
  r->own.fxaa = def->fxaa;
  r->own.luma = r->luma;
  r->own.layer = r->layer;
  if (!make_current(r, err)) {
    sc_renderer_free(r);
    return NULL;
  }
  GLint vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
  if (r->rw > vp[0] || r->rh > vp[1]) {
    sc_error_set(err,
                 "render: %d x %d (size x supersample) is larger than "
                 "the largest viewport %d x %d",
                 r->rw, r->rh, vp[0], vp[1]);
    sc_renderer_free(r);
    return NULL;
  }
  scTriMesh m;
  bool ok = upload_shape(sc_render_shape_box(&m), &m, &r->box) &&
            upload_shape(sc_render_shape_cone(&m, kConeSegments), &m, &r->cone);
  for (int i = 0; ok && i < kLevels; ++i) {
    int n = kRoundSegments[i];
    ok = upload_shape(sc_render_shape_cylinder(&m, n), &m, &r->cylinder[i]) &&
         upload_shape(sc_render_shape_sphere(&m, n, n / 2), &m, &r->sphere[i]);
  }
  ok = ok && make_ground_program(r);
  if (!ok || glGetError() != GL_NO_ERROR) {
    sc_error_set(err, "render: cannot set up the primitives (out of memory "
                      "or an OpenGL error)");
    sc_renderer_free(r);
    return NULL;
  }
  return r;
}

void sc_renderer_free(scRenderer *r) {
  if (!r)
    return;
  if (r->ctx && r->buffer && make_current(r, NULL)) {
    GpuMesh *shapes[2 + 2 * kLevels] = {&r->box, &r->cone};
    for (int i = 0; i < kLevels; ++i) {
      shapes[2 + 2 * i] = &r->cylinder[i];
      shapes[3 + 2 * i] = &r->sphere[i];
    }
    for (int i = 0; i < 2 + 2 * kLevels; ++i)
      if (shapes[i]->vbo)
        glDeleteBuffers(1, &shapes[i]->vbo);
    for (int i = 0; i < r->nmesh; ++i)
      if (r->mesh[i].gpu.vbo)
        glDeleteBuffers(1, &r->mesh[i].gpu.vbo);
    if (r->ground_prog)
      glDeleteProgram(r->ground_prog);
  }
  for (int i = 0; i < r->nmesh; ++i)
    free(r->mesh[i].path);
  free(r->mesh);
  for (int i = 0; i < r->nwarned; ++i)
    free(r->warned[i]);
  free(r->warned);
  if (r->ctx)
    OSMesaDestroyContext(r->ctx);
  free(r->buffer);
  free(r->pixels);
  free(r->luma);
  free(r->layer);
  free(r);
}

// --- the model's visuals
// ------------------------------------------------------

static const char *link_name(const scModel *m, int link) {
  return link >= 0 && link < m->nlink && m->link[link].name ? m->link[link].name
                                                            : "?";
}

// The mesh of a visual, loaded the first time; NULL (with one warning)
// when it cannot be drawn.
static const GpuMesh *mesh_of(scRenderer *r, const scModel *m,
                              const scGeom *g) {
  char msg[1024];
  if (!g->mesh_path) {
    if (!r->def.warn_unresolved)
      return NULL;
    snprintf(msg, sizeof msg,
             "link '%s': mesh '%s' was not found; visual "
             "skipped",
             link_name(m, g->link),
             g->mesh_uri ? g->mesh_uri : "(no file name)");
    warn_once(r, msg);
    return NULL;
  }
  for (int i = 0; i < r->nmesh; ++i)
    if (strcmp(r->mesh[i].path, g->mesh_path) == 0)
      return r->mesh[i].ok ? &r->mesh[i].gpu : NULL;
  if (r->nmesh == r->capmesh) {
    int cap = r->capmesh ? 2 * r->capmesh : 16;
    MeshEntry *e = realloc(r->mesh, (size_t)cap * sizeof *e);
    if (!e)
      return NULL;
    r->mesh = e;
    r->capmesh = cap;
  }
  MeshEntry *e = &r->mesh[r->nmesh];
  memset(e, 0, sizeof *e);
  e->path = malloc(strlen(g->mesh_path) + 1);
  if (!e->path)
    return NULL;
  strcpy(e->path, g->mesh_path);
  r->nmesh++;
  scRenderMesh rm;
  scError err = {{0}};
  char note[600];
  if (!sc_render_mesh_read(g->mesh_path, &rm, note, sizeof note, &err)) {
    snprintf(msg, sizeof msg, "link '%s': %s; visual skipped",
             link_name(m, g->link), err.message);
    warn_once(r, msg);
    return NULL;
  }
  if (*note) {
    snprintf(msg, sizeof msg, "link '%s': %s", link_name(m, g->link), note);
    warn_once(r, msg);
  }
  e->ok = upload_file_mesh(&rm, &e->gpu);
  sc_render_mesh_free(&rm);
  if (!e->ok) {
    snprintf(msg, sizeof msg,
             "link '%s': mesh '%s' is too large to draw; "
             "visual skipped",
             link_name(m, g->link), g->mesh_path);
    warn_once(r, msg);
  }
  return e->ok ? &e->gpu : NULL;
}

static bool finite_pose(const scPose *p) {
  for (int i = 0; i < 3; ++i)
    if (!isfinite(p->p[i]))
      return false;
  double n = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!isfinite(p->q[i]))
      return false;
    n += p->q[i] * p->q[i];
  }
  return n > 0.0;
}

static void scale_columns(double m[16], double sx, double sy, double sz) {
  for (int i = 0; i < 3; ++i) {
    m[i] *= sx;
    m[4 + i] *= sy;
    m[8 + i] *= sz;
  }
}

// The visual's mesh and world matrix (mesh frame to world); false when it
// is not drawn.
static bool visual_item(scRenderer *r, const scModel *m, const scPose *pose,
                        const scGeom *g, Item *it) {
  if (g->link < 0 || g->link >= m->nlink)
    return false;
  scPose world = sc_render_pose_mul(&pose[g->link], &g->origin);
  sc_render_pose_matrix(&world, it->m);
  it->round = 0;
  it->radius = 0.0;
  it->closed = true;
  it->flat = g->type == SC_GEOM_BOX;
  switch (g->type) {
  case SC_GEOM_BOX:
    it->mesh = &r->box;
    scale_columns(it->m, g->size[0], g->size[1], g->size[2]);
    break;
  case SC_GEOM_CYLINDER:
    it->mesh = &r->cylinder[0]; // the level is chosen with the view
    it->round = 1;
    it->radius = fabs(g->size[0]);
    scale_columns(it->m, g->size[0], g->size[0], g->size[1]);
    break;
  case SC_GEOM_SPHERE:
    it->mesh = &r->sphere[0];
    it->round = 2;
    it->radius = fabs(g->size[0]);
    scale_columns(it->m, g->size[0], g->size[0], g->size[0]);
    break;
  case SC_GEOM_MESH:
    it->mesh = mesh_of(r, m, g);
    it->closed = false; // files' windings cannot be trusted
    if (!it->mesh)
      return false;
    scale_columns(it->m, g->size[0], g->size[1], g->size[2]);
    break;
  default:
    return false;
  }
  bool unset = g->rgba[0] == 0.0 && g->rgba[1] == 0.0 && g->rgba[2] == 0.0 &&
               g->rgba[3] == 0.0;
  for (int i = 0; i < 4; ++i) {
    double c = unset ? kDefaultColour[i] : g->rgba[i];
    it->rgba[i] = c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c;
  }
  if (it->rgba[3] <= 0.0)
    it->rgba[3] = 1.0; // documented: alpha 0 = opaque
  return true;
}

static void grow_box(const Item *it, double lo[3], double hi[3]) {
  for (int c = 0; c < 8; ++c) {
    double v[3] = {c & 1 ? it->mesh->hi[0] : it->mesh->lo[0],
                   c & 2 ? it->mesh->hi[1] : it->mesh->lo[1],
                   c & 4 ? it->mesh->hi[2] : it->mesh->lo[2]};
    for (int i = 0; i < 3; ++i) {
      double w = it->m[i] * v[0] + it->m[4 + i] * v[1] + it->m[8 + i] * v[2] +
                 it->m[12 + i];
      if (w < lo[i])
        lo[i] = w;
      if (w > hi[i])
        hi[i] = w;
    }
  }
}

// Whether item a lies inside the box item b: the corners of a's mesh
// bounds, in b's frame, within b's (a box is convex: a's mesh lies in its
// bounds, so a lies in b).
static bool inside_box(const Item *a, const Item *b) {
  const double *m = b->m;
  // b's columns x, y, z (its size in them) and origin: invert the 3 x 3.
  double c00 = m[5] * m[10] - m[9] * m[6], c01 = m[9] * m[2] - m[1] * m[10],
         c02 = m[1] * m[6] - m[5] * m[2];
  double det = m[0] * c00 + m[4] * c01 + m[8] * c02;
  if (!(fabs(det) > 1e-300))
    return false;
  double inv[9] = {c00 / det,
                   c01 / det,
                   c02 / det,
                   (m[8] * m[6] - m[4] * m[10]) / det,
                   (m[0] * m[10] - m[8] * m[2]) / det,
                   (m[4] * m[2] - m[0] * m[6]) / det,
                   (m[4] * m[9] - m[8] * m[5]) / det,
                   (m[8] * m[1] - m[0] * m[9]) / det,
                   (m[0] * m[5] - m[4] * m[1]) / det};
  for (int c = 0; c < 8; ++c) {
    double v[3] = {c & 1 ? a->mesh->hi[0] : a->mesh->lo[0],
                   c & 2 ? a->mesh->hi[1] : a->mesh->lo[1],
                   c & 4 ? a->mesh->hi[2] : a->mesh->lo[2]};
    double w[3];
    for (int i = 0; i < 3; ++i)
      w[i] = a->m[i] * v[0] + a->m[4 + i] * v[1] + a->m[8 + i] * v[2] +
             a->m[12 + i] - m[12 + i];
    for (int i = 0; i < 3; ++i) {
      // row i of the inverse: inv[i], inv[3 + i], inv[6 + i] (column-major)
      double u = inv[i] * w[0] + inv[3 + i] * w[1] + inv[6 + i] * w[2];
      if (!(u >= b->mesh->lo[i] && u <= b->mesh->hi[i]))
        return false;
    }
  }
  return true;
}

// Items whose shadow another's covers: those inside a box item (of two
// boxes inside each other, the later one). The shadow is written, not
// blended, so leaving them out changes no pixel.
static bool *shadowed_by_others(const scRenderer *r, const Item *items,
                                int count) {
  bool *skip = calloc((size_t)(count > 0 ? count : 1), sizeof *skip);
  if (!skip)
    return NULL;
  for (int a = 0; a < count; ++a)
    for (int b = 0; b < count && !skip[a]; ++b)
      if (b != a && items[b].mesh == &r->box &&
          inside_box(&items[a], &items[b]))
        skip[a] = items[a].mesh != &r->box || b < a ||
                  !inside_box(&items[b], &items[a]);
  return skip;
}

static bool check_scene(const scRenderScene *s, scError *err) {
  if (s->model) {
    if (!s->link_pose || s->nlink != s->model->nlink) {
      sc_error_set(err,
                   "render: %d link poses given for a model of %d "
                   "links",
                   s->link_pose ? s->nlink : 0, s->model->nlink);
      return false;
    }
    for (int i = 0; i < s->nlink; ++i) {
      if (!finite_pose(&s->link_pose[i])) {
        sc_error_set(err,
                     "render: link '%s': pose is not finite (or its "
                     "quaternion is zero)",
                     link_name(s->model, i));
        return false;
      }
    }
  }
  if (!sc_render_camera_check(s, err))
    return false;
  const scRenderGround *g = &s->ground;
  if (!isfinite(g->height_m) || !(fabs(g->slope_rad) < 1.4) ||
      !(g->grid_m >= 0.0) || !isfinite(g->grid_m)) {
    sc_error_set(err, "render: ground height, slope (|slope| < 1.4 rad) or "
                      "grid (>= 0 m) out of range");
    return false;
  }
  const scRenderOverlay *o = &s->overlay;
  if (o->show_arrows && o->narrow > 0) {
    if (!o->arrow || !(o->arrow_m_per_n > 0.0) || !isfinite(o->arrow_m_per_n)) {
      sc_error_set(err, "render: force arrows need an array and a scale "
                        "arrow_m_per_n > 0");
      return false;
    }
  }
  if (!isfinite(o->time_s) ||
      (o->has_engine_speed && !isfinite(o->engine_speed_rad_s)) ||
      (o->has_vehicle_speed && !isfinite(o->vehicle_speed_m_s))) {
    sc_error_set(err, "render: overlay time or speeds are not finite");
    return false;
  }
  return true;
}

// Items for every visual that can be drawn (NULL meshes left out), and
// their bounding box (lo > hi when there are none). The caller frees.
static Item *collect(scRenderer *r, const scModel *m, const scPose *pose,
                     int *count, double lo[3], double hi[3]) {
  for (int i = 0; i < 3; ++i) {
    lo[i] = INFINITY;
    hi[i] = -INFINITY;
  }
  *count = 0;
  if (!m || m->nvisual <= 0)
    return NULL;
  Item *items = malloc((size_t)m->nvisual * sizeof *items);
  if (!items)
    return NULL;
  for (int v = 0; v < m->nvisual; ++v) {
    Item *it = &items[*count];
    if (!visual_item(r, m, pose, &m->visual[v], it))
      continue;
    grow_box(it, lo, hi);
    ++*count;
  }
  return items;
}

static bool bounds_of(scRenderer *r, const scModel *m, const scPose *pose,
                      int nlink, double lo[3], double hi[3]) {
  int n = 0;
  Item *items = collect(r, m, pose, &n, lo, hi);
  free(items);
  if (n > 0)
    return true;
  // No visual: the links' origins.
  for (int l = 0; m && l < nlink; ++l)
    for (int i = 0; i < 3; ++i) {
      if (pose[l].p[i] < lo[i])
        lo[i] = pose[l].p[i];
      if (pose[l].p[i] > hi[i])
        hi[i] = pose[l].p[i];
    }
  return m && nlink > 0;
}

bool sc_render_bounds(scRenderer *r, const scModel *m, const scPose *pose,
                      int nlink, double lo[3], double hi[3]) {
  if (!m || !pose || nlink != m->nlink || !make_current(r, NULL))
    return false;
  return bounds_of(r, m, pose, nlink, lo, hi);
}

// --- the view (framing: camera.c) --------------------------------------------

bool sc_render_view(scRenderer *r, const scRenderScene *s, scRenderView *out,
                    scError *err) {
  if (!check_scene(s, err) || !make_current(r, err))
    return false;
  double lo[3], hi[3];
  bounds_of(r, s->model, s->link_pose, s->nlink, lo, hi);
  sc_render_resolve_view(s, lo, hi, r->def.width, r->def.height, out);
  return true;
}

// --- drawing ----------------------------------------------------------------

// Draws a mesh in the current colour; `own_colours`: the vertices that
// have their own colour (a mesh file's) are drawn in it (the current
// colour is restored after).
static void draw_mesh_coloured(const GpuMesh *g, bool own_colours) {
  GLsizei stride = g->stride * (GLsizei)sizeof(float);
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  glVertexPointer(3, GL_FLOAT, stride, (const void *)0);
  glNormalPointer(GL_FLOAT, stride, (const void *)(3 * sizeof(float)));
  GLsizei first = 0;
  if (own_colours && g->ncoloured > 0) {
    GLfloat current[4];
    glGetFloatv(GL_CURRENT_COLOR, current);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, stride, (const void *)(6 * sizeof(float)));
    glDrawArrays(GL_TRIANGLES, 0, g->ncoloured);
    glDisableClientState(GL_COLOR_ARRAY);
    glColor4fv(current);
    first = g->ncoloured;
  }
  if (first < g->nvert)
    glDrawArrays(GL_TRIANGLES, first, g->nvert - first);
}

static void draw_mesh(const GpuMesh *g) { draw_mesh_coloured(g, false); }

static double det3(const double m[16]) {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) -
         m[4] * (m[1] * m[10] - m[9] * m[2]) +
         m[8] * (m[1] * m[6] - m[5] * m[2]);
}

// Draws an item; `cull`: closed primitives lose their back faces (a
// mirroring scale turns the winding over), and the pass is the lit one (a
// mesh file's own colours apply; the shadow's pass has none).
// The item at its round shape's coarsest level: shadows need no detail.
static Item coarsest(const scRenderer *r, const Item *it) {
  Item c = *it;
  if (c.round) c.mesh = c.round == 1 ? &r->cylinder[0] : &r->sphere[0];
  return c;
}

static void draw_item(const Item *it, bool cull) {
  glShadeModel(it->flat ? GL_FLAT : GL_SMOOTH);
  if (cull && it->closed) {
    glEnable(GL_CULL_FACE);
    glFrontFace(det3(it->m) < 0.0 ? GL_CW : GL_CCW);
  } else {
    glDisable(GL_CULL_FACE);
  }
  glPushMatrix();
  glMultMatrixd(it->m);
  draw_mesh_coloured(it->mesh, cull);
  glPopMatrix();
}

// The level of detail of each round item for this view: the coarsest
// whose polygon (n segments: r (1 - cos(pi / n)) inside the circle of
// radius r at its vertices' mid-edges) departs from the outline by at
// most kSagittaPx.
static void choose_levels(scRenderer *r, Item *items, int count,
                          const scRenderView *v) {
  double focal = 0.5 * v->height / tan(0.5 * v->fov_deg * M_PI / 180.0);
  for (int i = 0; i < count; ++i) {
    Item *it = &items[i];
    if (!it->round)
      continue;
    double d = 0.0;
    for (int k = 0; k < 3; ++k)
      d += (it->m[12 + k] - v->eye[k]) * (it->m[12 + k] - v->eye[k]);
    d = fmax(sqrt(d) - it->radius, v->near_m);
    double r_px = it->radius * focal / d; // its radius on the image
    double needed =
        r_px > kSagittaPx ? M_PI / acos(1.0 - kSagittaPx / r_px) : 0.0;
    int level = 0;
    while (level + 1 < kLevels && kRoundSegments[level] < needed)
      ++level;
    it->mesh = it->round == 1 ? &r->cylinder[level] : &r->sphere[level];
  }
}

static void set_light(GLenum light, const double dir[3],
                      const GLfloat diffuse[4], bool specular) {
  double n = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  GLfloat pos[4] = {(GLfloat)(dir[0] / n), (GLfloat)(dir[1] / n),
                    (GLfloat)(dir[2] / n), 0.0f};
  static const GLfloat zero[4] = {0, 0, 0, 1};
  glLightfv(light, GL_POSITION, pos);
  glLightfv(light, GL_DIFFUSE, diffuse);
  glLightfv(light, GL_AMBIENT, zero);
  glLightfv(light, GL_SPECULAR, specular ? kSpecular : zero);
  glEnable(light);
}

// Lambert factor of the lights on a surface with unit normal n.
static double lit(const double n[3]) {
  const double *dirs[2] = {kKeyDir, kFillDir};
  const GLfloat *diffuse[2] = {kKeyDiffuse, kFillDiffuse};
  double sum = kAmbient[0];
  for (int i = 0; i < 2; ++i) {
    const double *d = dirs[i];
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double c = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len;
    if (c > 0.0)
      sum += diffuse[i][0] * c;
  }
  return sum;
}

// The ground's colours and fog, for the shader and for ground.c.
static scGroundLook ground_look(const scRenderGround *g, double grid,
                                double fog_start, double fog_end) {
  // The cell colours as lit on flat ground, scaled by the light on this
  // slope (the plane is flat: one factor for all of it).
  double n[3] = {-sin(g->slope_rad), 0.0, cos(g->slope_rad)},
         flat[3] = {0.0, 0.0, 1.0};
  double k = lit(n) / lit(flat);
  scGroundLook l;
  static const double light[3] = {0.66, 0.66, 0.645},
                      dark[3] = {0.60, 0.60, 0.585};
  for (int i = 0; i < 3; ++i) {
    l.light_cell[i] = (GLfloat)(light[i] * k);
    l.dark_cell[i] = (GLfloat)(dark[i] * k);
    l.line_colour[i] = (GLfloat)(0.44 * k);
    l.fog_colour[i] = kBackground[i];
  }
  l.line_half = 0.018f;
  l.grid_m = grid;
  l.fog_start_m = fog_start;
  l.fog_end_m = fog_end;
  return l;
}

static void draw_ground(scRenderer *r, const scRenderGround *g,
                        const scRenderView *v, const scGroundLook *l) {
  double extent = v->far_m / 1.5, grid = l->grid_m;
  double cx = v->target[0], cy = v->target[1];
  double c = cos(g->slope_rad), t = tan(g->slope_rad);
  GLuint p = r->ground_prog;
  glUseProgram(p);
  glUniform3fv(glGetUniformLocation(p, "light_cell"), 1, l->light_cell);
  glUniform3fv(glGetUniformLocation(p, "dark_cell"), 1, l->dark_cell);
  glUniform3fv(glGetUniformLocation(p, "line_colour"), 1, l->line_colour);
  glUniform3fv(glGetUniformLocation(p, "fog_colour"), 1, l->fog_colour);
  glUniform1f(glGetUniformLocation(p, "line_half"), l->line_half);
  glUniform1f(glGetUniformLocation(p, "fog_start"), (GLfloat)l->fog_start_m);
  glUniform1f(glGetUniformLocation(p, "fog_end"), (GLfloat)l->fog_end_m);
  glBegin(GL_QUADS);
  static const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    double x = cx + corner[i][0] * extent, y = cy + corner[i][1] * extent;
    // Cell coordinates: distance along the surface, in grid cells.
    glTexCoord2d(x / c / grid, y / grid);
    glVertex3d(x, y, g->height_m + x * t);
  }
  glEnd();
  glUseProgram(0);
}

// Projects onto the ground plane along the key light: the shadow matrix
// (P.L) I - L P^T for the plane P and the directional light L.
static void shadow_matrix(const scRenderGround *g, double m[16]) {
  double n = sqrt(kKeyDir[0] * kKeyDir[0] + kKeyDir[1] * kKeyDir[1] +
                  kKeyDir[2] * kKeyDir[2]);
  double L[4] = {kKeyDir[0] / n, kKeyDir[1] / n, kKeyDir[2] / n, 0.0};
  // Plane -sin(s) x + cos(s) z - h cos(s) = 0.
  double s = sin(g->slope_rad), c = cos(g->slope_rad);
  double P[4] = {-s, 0.0, c, -g->height_m * c};
  double dot = P[0] * L[0] + P[1] * L[1] + P[2] * L[2] + P[3] * L[3];
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row)
      m[col * 4 + row] = (row == col ? dot : 0.0) - L[row] * P[col];
}

// The key light must be above the ground to cast shadows on it.
static bool light_above(const scRenderGround *g) {
  return -sin(g->slope_rad) * kKeyDir[0] + cos(g->slope_rad) * kKeyDir[2] > 0.1;
}

// Point k of what bounds the drawing: corner k (0..7) of the visuals' box
// lo..hi, or (8..15) corner k - 8 projected onto the ground along the key
// light by the shadow matrix sm (the shadow of the box contains every
// visual's).
static void bounding_point(int k, const double lo[3], const double hi[3],
                           const double sm[16], double p[3]) {
  int c = k % 8;
  p[0] = c & 1 ? hi[0] : lo[0];
  p[1] = c & 2 ? hi[1] : lo[1];
  p[2] = c & 4 ? hi[2] : lo[2];
  if (k < 8)
    return;
  double q[4];
  for (int i = 0; i < 4; ++i)
    q[i] = sm[i] * p[0] + sm[4 + i] * p[1] + sm[8 + i] * p[2] + sm[12 + i];
  for (int i = 0; i < 3; ++i)
    p[i] = q[i] / q[3];
}

// The farthest distance from the eye [m] of anything OpenGL's fixed
// function draws: the visuals' box and, with the shadow, its shadow.
static double farthest_drawn(const double lo[3], const double hi[3],
                             const scRenderGround *g, bool shadow,
                             const double eye[3]) {
  double sm[16], far = 0.0;
  shadow_matrix(g, sm);
  for (int k = 0; k < (shadow ? 16 : 8); ++k) {
    double p[3], d = 0.0;
    bounding_point(k, lo, hi, sm, p);
    for (int i = 0; i < 3; ++i)
      d += (p[i] - eye[i]) * (p[i] - eye[i]);
    far = fmax(far, sqrt(d));
  }
  return far;
}

static void draw_arrows(scRenderer *r, const scRenderOverlay *o,
                        double radius) {
  double rs = kArrowShaft * radius, rh = kArrowHead * radius;
  glColor4dv(kArrowColour);
  glShadeModel(GL_SMOOTH); // (round: a box's flat drawing may precede)
  for (int a = 0; a < o->narrow; ++a) {
    const double *p = o->arrow[a].point, *f = o->arrow[a].force;
    double len =
        o->arrow_m_per_n * sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (!isfinite(len) || !(len > 1e-3 * radius))
      continue;
    bool finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
    if (!finite)
      continue;
    double z[3] = {f[0], f[1], f[2]},
           n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int i = 0; i < 3; ++i)
      z[i] /= n;
    // Any x, y that complete z to a right-handed frame.
    double helper[3] = {1, 0, 0};
    if (fabs(z[0]) > 0.9) {
      helper[0] = 0;
      helper[1] = 1;
    }
    double x[3] = {helper[1] * z[2] - helper[2] * z[1],
                   helper[2] * z[0] - helper[0] * z[2],
                   helper[0] * z[1] - helper[1] * z[0]};
    double xn = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int i = 0; i < 3; ++i)
      x[i] /= xn;
    double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                   z[0] * x[1] - z[1] * x[0]};
    double head = fmin(0.4 * len, 0.07 * radius), shaft = len - head;
    double m[16];
    // Shaft: the unit cylinder centred at half its length.
    for (int i = 0; i < 3; ++i) {
      m[i] = x[i] * rs;
      m[4 + i] = y[i] * rs;
      m[8 + i] = z[i] * shaft;
      m[12 + i] = p[i] + z[i] * 0.5 * shaft;
    }
    m[3] = m[7] = m[11] = 0.0;
    m[15] = 1.0;
    glPushMatrix();
    glMultMatrixd(m);
    draw_mesh(&r->cylinder[1]);
    glPopMatrix();
    // Head: the unit cone from the end of the shaft.
    for (int i = 0; i < 3; ++i) {
      m[i] = x[i] * rh;
      m[4 + i] = y[i] * rh;
      m[8 + i] = z[i] * head;
      m[12 + i] = p[i] + z[i] * shaft;
    }
    glPushMatrix();
    glMultMatrixd(m);
    draw_mesh(&r->cone);
    glPopMatrix();
  }
}

static int by_depth_far_first(const void *a, const void *b) {
  double da = ((const Item *)a)->depth, db = ((const Item *)b)->depth;
  return da > db ? -1 : da < db ? 1 : 0;
}

int sc_render_overlay_lines(const scRenderOverlay *o,
                            char lines[][SC_RENDER_LINE]) {
  int n = 0;
  if (o->title && *o->title)
    snprintf(lines[n++], SC_RENDER_LINE, "%s", o->title);
  if (o->has_time)
    snprintf(lines[n++], SC_RENDER_LINE, "t = %.3f s", o->time_s);
  if (o->has_engine_speed)
    snprintf(lines[n++], SC_RENDER_LINE, "engine %.0f rpm",
             o->engine_speed_rad_s * 60.0 / (2.0 * M_PI));
  if (o->has_vehicle_speed)
    snprintf(lines[n++], SC_RENDER_LINE, "speed %.1f km/h",
             o->vehicle_speed_m_s * 3.6);
  if (o->has_gear) {
    if (o->gear == 0)
      snprintf(lines[n++], SC_RENDER_LINE, "neutral");
    else
      snprintf(lines[n++], SC_RENDER_LINE, "gear %d", o->gear);
  }
  if (o->show_arrows && o->narrow > 0)
    snprintf(lines[n++], SC_RENDER_LINE, "arrows: 1 m = %.4g N",
             1.0 / o->arrow_m_per_n);
  return n;
}

// The image rectangle [px] that holds everything OpenGL draws, the hard
// edges that fxaa smooths: the visuals' box lo..hi, with the shadow its
// projection onto the ground along the key light, and each force arrow
// within a capsule of radius head_m about its ends (the cubes of that
// half-size about them), with 3 px for rounding. Points in front of the
// eye project to the hull of their corners; false (use the whole image)
// if one is not in front.
static bool edge_rect(const scRenderScene *s, const scRenderView *v,
                      const double lo[3], const double hi[3], bool shadow,
                      double head_m, int rect[4]) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  double sm[16] = {0};
  if (shadow)
    shadow_matrix(&s->ground, sm);
  int nbox = lo[0] <= hi[0] ? 8 * (shadow ? 2 : 1) : 0;
  const scRenderOverlay *o = &s->overlay;
  int narrow = o->show_arrows ? o->narrow : 0;
  for (int k = 0; k < nbox + 16 * narrow; ++k) {
    double p[3];
    int c = k % 8;
    if (k < nbox) {
      bounding_point(k, lo, hi, sm, p);
    } else {
      int a = (k - nbox) / 16;
      bool tip = (k - nbox) / 8 % 2;
      for (int i = 0; i < 3; ++i)
        p[i] = o->arrow[a].point[i] +
               (tip ? o->arrow_m_per_n * o->arrow[a].force[i] : 0.0) +
               (c & (1 << i) ? head_m : -head_m);
    }
    double q[2];
    if (!sc_render_project(v, p, q) || !isfinite(q[0]) || !isfinite(q[1]))
      return false;
    x0 = fmin(x0, q[0]);
    y0 = fmin(y0, q[1]);
    x1 = fmax(x1, q[0]);
    y1 = fmax(y1, q[1]);
  }
  const double m = 3.0; // rounding, and a pixel's reach
  x0 = fmax(x0 - m, 0.0);
  y0 = fmax(y0 - m, 0.0);
  x1 = fmin(x1 + m, (double)v->width);
  y1 = fmin(y1 + m, (double)v->height);
  if (!(x0 < x1 && y0 < y1)) {
    rect[0] = rect[1] = rect[2] = rect[3] = 0; // nothing drawn in view
    return true;
  }
  rect[0] = (int)floor(x0);
  rect[1] = (int)floor(y0);
  rect[2] = (int)ceil(x1);
  rect[3] = (int)ceil(y1);
  return true;
}

bool sc_render_frame(scRenderer *r, const scRenderScene *s, scError *err) {
  return sc_render_frame_into(r, s, r->pixels, err);
}

// What finishing the frame needs, into d: where the drawing lies in the
// buffer, the view, the ground's look, fxaa's rectangle, the text.
static void keep_drawing(scRenderer *r, const scRenderScene *s,
                         scRenderDrawing *d, bool cpu_ground,
                         const scRenderView *v, const scGroundLook *look,
                         const int rect[4]) {
  d->cpu_ground = cpu_ground;
  d->ground = s->ground;
  d->view = *v;
  d->look = *look;
  memcpy(d->fxaa_rect, rect, sizeof d->fxaa_rect);
  d->nline = s->overlay.show_text ? sc_render_overlay_lines(&s->overlay,
                                                            d->lines)
                                  : 0;
  const int *fb = r->fb;
  int part[4] = {fb[0], fb[1], fb[0] + fb[2], fb[1] + fb[3]};
  memcpy(d->part, part, sizeof part);
  d->rgba = r->buffer + ((size_t)fb[1] * r->rw + fb[0]) * 4;
  d->stride = r->rw;
}

static bool draw_frame(scRenderer *r, const scRenderScene *s,
                       scRenderDrawing *out, scError *err) {
  if (!check_scene(s, err) || !make_current(r, err))
    return false;
  int count = 0;
  double lo[3], hi[3];
  Item *items = collect(r, s->model, s->link_pose, &count, lo, hi);
  if (s->model && s->model->nvisual > 0 && !items) {
    sc_error_set(err, "render: out of memory");
    return false;
  }
  r->drawn = count;
  if (count == 0)
    bounds_of(r, s->model, s->link_pose, s->nlink, lo, hi);
  scRenderView v;
  sc_render_resolve_view(s, lo, hi, r->def.width, r->def.height, &v);
  choose_levels(r, items, count, &v);
  double radius = 0.0;
  for (int i = 0; i < 3; ++i)
    radius += lo[i] <= hi[i] ? 0.25 * (hi[i] - lo[i]) * (hi[i] - lo[i]) : 0.0;
  radius = sqrt(radius);
  if (!(radius > 0.0))
    radius = 0.5;

  const scRenderGround *g = &s->ground;
  // The ground on the CPU under the drawing (ground.c), when the eye is
  // above it: the drawing starts transparent, and what lies below the
  // ground is clipped away, as the ground would hide it.
  double plane[4] = {-sin(g->slope_rad), 0.0, cos(g->slope_rad),
                     -g->height_m * cos(g->slope_rad)};
  // (An eye within a micrometre of the plane gets the shader: ground.c
  // needs it clearly above.)
  bool cpu_ground = g->show && !r->def.ground_shader &&
                    plane[0] * v.eye[0] + plane[2] * v.eye[2] + plane[3] > 1e-6;
  double view[16], proj[16];
  sc_render_view_matrices(&v, view, proj);
  if (cpu_ground)
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  else
    glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
  glClearStencil(0);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  // Everything OpenGL draws this frame lies in rect (image pixels): fxaa
  // works there. The clear is of all of it: a scissored clear, of only
  // where this frame and the last drew, cost llvmpipe more than a whole
  // one (4.3 against 3.1 ms of its thread a car frame).
  bool shadow_cast = g->show && g->shadow && count > 0 && light_above(g);
  int rect[4] = {0, 0, r->def.width, r->def.height};
  if (!edge_rect(s, &v, lo, hi, shadow_cast, kArrowHead * radius, rect)) {
    rect[0] = rect[1] = 0;
    rect[2] = r->def.width;
    rect[3] = r->def.height;
  }
  bool direct = cpu_ground && r->def.supersample == 1;
  if (!fit_framebuffer(r, direct, rect, err))
    return false;
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(proj);
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  // The scene's depths in the far half of the depth buffer, the force
  // arrows' in the near half: the arrows are drawn over everything with
  // their own depth test and no clear of the depth buffer in between
  // (a clear costs llvmpipe as much as 0.6 ms a 1280 x 720 frame).
  glDepthRange(kSceneDepth, 1.0);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
  glEnable(GL_LIGHTING);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, kAmbient);
  set_light(GL_LIGHT0, kKeyDir, kKeyDiffuse, true);
  set_light(GL_LIGHT1, kFillDir, kFillDiffuse, false);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, kSpecular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, kShininess);
  glFogi(GL_FOG_MODE, GL_LINEAR);
  glFogfv(GL_FOG_COLOR, kBackground);
  double d_target = 0.0;
  for (int i = 0; i < 3; ++i)
    d_target += (v.target[i] - v.eye[i]) * (v.target[i] - v.eye[i]);
  d_target = sqrt(d_target);
  double fog_start = d_target + 2.0 * radius, fog_end = v.far_m / 1.5;
  // Fog only where something drawn may lie beyond its start (a camera far
  // from the model): nearer, its factor is 1 and it changes no pixel, but
  // llvmpipe's per-fragment fog costs about 1 ms a 1280 x 720 car frame.
  // (The ground's fog is the CPU's or the shader's own.)
  if (count == 0 ||
      farthest_drawn(lo, hi, g, shadow_cast, v.eye) >= 0.999 * fog_start)
    glEnable(GL_FOG);
  else
    glDisable(GL_FOG);
  glFogf(GL_FOG_START, (GLfloat)fog_start);
  glFogf(GL_FOG_END, (GLfloat)fog_end);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glDisable(GL_BLEND);
  scGroundLook look =
      ground_look(g, sc_render_grid_spacing(g, lo, hi), fog_start, fog_end);

  // Opaque visuals first: the ground drawn after them is depth-tested
  // against them, so that llvmpipe shades none of the ground they hide.
  if (cpu_ground) {
    glClipPlane(GL_CLIP_PLANE0, plane); // in the world: the view is loaded
    glEnable(GL_CLIP_PLANE0);
  }
  int ntrans = 0;
  for (int i = 0; i < count; ++i) {
    if (items[i].rgba[3] < 1.0) {
      ++ntrans;
      continue;
    }
    glColor4dv(items[i].rgba);
    draw_item(&items[i], true);
  }
  glDisable(GL_CULL_FACE);
  glDisable(GL_CLIP_PLANE0);

  if (cpu_ground && g->shadow && count > 0 && light_above(g)) {
    // The shadow on the ground where the ground is seen (depth-tested
    // against the visuals), as premultiplied black of alpha kShadowAlpha,
    // written, not blended: once per pixel however many shadows overlap.
    // The fog blends black towards kShadowAlpha times its colour, which is
    // the premultiplied fogged black. A closed primitive's faces towards
    // the light (or those away from it) cover its whole shadow: half of
    // them are culled, as in the lit pass.
    double sm[16];
    shadow_matrix(g, sm);
    GLfloat fog_shadow[4];
    for (int i = 0; i < 3; ++i)
      fog_shadow[i] = kShadowAlpha * kBackground[i];
    fog_shadow[3] = kShadowAlpha;
    glFogfv(GL_FOG_COLOR, fog_shadow);
    glDisable(GL_LIGHTING);
    // The shadow writes its depth (the ground's) and passes only in front
    // of what is there: where one shadow has been written, another at the
    // same depth fails the test and costs llvmpipe no write.
    glDepthFunc(GL_LESS);
    glColor4f(0.0f, 0.0f, 0.0f, kShadowAlpha);
    glPushMatrix();
    glMultMatrixd(sm);
    bool *skip = shadowed_by_others(r, items, count);
    for (int i = 0; i < count; ++i) {
      if (skip && skip[i])
        continue;
      Item coarse = coarsest(r, &items[i]);
      if (coarse.closed) {
        glEnable(GL_CULL_FACE);
        glFrontFace(det3(coarse.m) < 0.0 ? GL_CW : GL_CCW);
      } else {
        glDisable(GL_CULL_FACE);
      }
      glPushMatrix();
      glMultMatrixd(coarse.m);
      draw_mesh(coarse.mesh);
      glPopMatrix();
    }
    free(skip);
    glPopMatrix();
    glDisable(GL_CULL_FACE);
    glFogfv(GL_FOG_COLOR, kBackground);
    glEnable(GL_LIGHTING);
    glDepthFunc(GL_LEQUAL);
  }
  if (g->show && !cpu_ground) {
    // The ground marks the stencil where it is seen, so that shadows fall
    // only on it, darken each pixel once, and need no depth test. It
    // writes no depth: nothing drawn later lies under it.
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glDepthMask(GL_FALSE);
    draw_ground(r, g, &v, &look);
    if (g->shadow && count > 0 && light_above(g)) {
      double sm[16];
      shadow_matrix(g, sm);
      glDisable(GL_LIGHTING);
      glDisable(GL_DEPTH_TEST);
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glStencilFunc(GL_EQUAL, 1, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
      glColor4f(0.0f, 0.0f, 0.0f, kShadowAlpha);
      glPushMatrix();
      glMultMatrixd(sm);
      for (int i = 0; i < count; ++i) {
        // Shadows need no detail: the coarsest level.
        Item coarse = coarsest(r, &items[i]);
        draw_item(&coarse, false);
      }
      glPopMatrix();
      glDisable(GL_BLEND);
      glEnable(GL_DEPTH_TEST);
      glEnable(GL_LIGHTING);
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_STENCIL_TEST);
  }

  // The translucent visuals, far to near, over the ground.
  if (ntrans > 0) {
    Item *trans = malloc((size_t)ntrans * sizeof *trans);
    if (trans) {
      int k = 0;
      for (int i = 0; i < count; ++i) {
        if (items[i].rgba[3] >= 1.0)
          continue;
        trans[k] = items[i];
        double d = 0.0;
        for (int j = 0; j < 3; ++j)
          d +=
              (items[i].m[12 + j] - v.eye[j]) * (items[i].m[12 + j] - v.eye[j]);
        trans[k++].depth = d;
      }
      qsort(trans, (size_t)ntrans, sizeof *trans, by_depth_far_first);
      glEnable(GL_BLEND);
      // Alpha accumulates as coverage, for the ground composited under.
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE,
                          GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
      for (int i = 0; i < ntrans; ++i) {
        glColor4dv(trans[i].rgba);
        draw_item(&trans[i], true);
      }
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glDisable(GL_CULL_FACE);
      free(trans);
    }
  }
  free(items);

  // Force arrows over everything (a mount is inside the body).
  const scRenderOverlay *o = &s->overlay;
  if (o->show_arrows && o->narrow > 0) {
    glDepthRange(0.0, kSceneDepth);
    glDisable(GL_FOG);
    glEnable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    draw_arrows(r, o, radius);
    glDisable(GL_CULL_FACE);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glFinish();
  GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    sc_error_set(err, "render: OpenGL error 0x%x", (unsigned)e);
    return false;
  }
  keep_drawing(r, s, out, cpu_ground, &v, &look, rect);
  return true;
}

// OpenGL's part (draw_frame), then the CPU's (drawing.c).
bool sc_render_frame_rows(scRenderer *r, const scRenderScene *s,
                          unsigned char *rgb, size_t stride, scError *err) {
  if (stride < (size_t)r->def.width * 3) {
    sc_error_set(err, "render: image rows %zu bytes apart, less than a row "
                      "of %d pixels",
                 stride, r->def.width);
    return false;
  }
  return draw_frame(r, s, &r->own, err) &&
         sc_render_drawing_finish(&r->own, rgb, stride, err);
}

bool sc_render_frame_into(scRenderer *r, const scRenderScene *s,
                          unsigned char *image, scError *err) {
  return sc_render_frame_rows(r, s, image, (size_t)r->def.width * 3, err);
}

scRenderScene sc_render_scene_default(const scModel *model,
                                      const scPose *link_pose) {
  scRenderScene s;
  memset(&s, 0, sizeof s);
  s.model = model;
  s.link_pose = link_pose;
  s.nlink = model ? model->nlink : 0;
  s.camera.mode = SC_CAMERA_FRAME;
  s.camera.fov_deg = 40.0;
  s.camera.link = -1;
  s.camera.azimuth_deg = 60.0;
  s.camera.elevation_deg = 20.0;
  s.camera.distance_m = 0.0;
  s.camera.orbit_rate_deg_s = 30.0;
  s.ground.show = true;
  s.ground.height_m = 0.0;
  s.ground.slope_rad = 0.0;
  s.ground.grid_m = 0.0;
  s.ground.shadow = true;
  s.overlay.show_text = true;
  s.overlay.show_arrows = true;
  s.overlay.arrow_m_per_n = 1e-3;
  return s;
}
