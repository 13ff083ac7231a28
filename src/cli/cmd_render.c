// sidcar render: a still of a URDF model at rest (every joint at 0), or a
// turntable animation of it (PNG frames and/or a video through ffmpeg),
// drawn off-screen by the renderer (render/, docs/render.md).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "cli_model.h"
#include "commands.h"
#include "options.h"
#include "sidcar/output_file.h"
#include "sidcar/model.h"
#include "sidcar/render.h"

typedef struct RenderArgs {
  const char *output, *size, *package_path, *eye, *target, *follow, *title;
  const char *frames, *video;
  int camera, aa;
  double azimuth, elevation, distance, fov, slope_pct, ground_z, grid;
  double duration, fps, orbit_rate;
  bool no_ground, no_shadow, no_text, collision;
} RenderArgs;

static const char *const kCameras[] = {"frame", "fixed", "follow", "orbit",
                                       NULL};
static const char *const kAa[] = {"none", "fxaa", "2x", "3x", "4x", NULL};
enum { kAaNone, kAaFxaa, kAa2, kAa3, kAa4 };

#define NUM(name, field, unit, def, help) \
  SC_OPT_NUM(name, &a->field, unit, def, help)
#define STR_AS(name, meta, field, def, help) \
  SC_OPT_STR_AS(name, meta, &a->field, def, help)
#define STR(name, field, def, help) \
  SC_OPT_STR(name, &a->field, def, help)
#define FLAG(name, field, help)                                                \
  { name, SC_OPT_FLAG, &a->field, "", "off", help, NULL, false, NULL }

static void make_spec(RenderArgs *a, scOption *opt, size_t cap,
                      const char **positional, scCommandSpec *spec) {
  scOption table[] = {
      STR("output", output, "required without --frames or --video",
          "the still, a PNG file"),
      STR_AS("size", "WxH", size, "1280x720", "image size WIDTHxHEIGHT [px]"),
      STR_AS("package-path", "DIRS", package_path, "$ROS_PACKAGE_PATH",
          "colon-separated directories for package://NAME/PATH meshes"),
      {"camera", SC_OPT_CHOICE, &a->camera, "",
       "frame (orbit with --frames or --video)",
       "frame: the whole model from --azimuth/--elevation; fixed: --eye "
       "and --target; follow: tracks --follow LINK; orbit: turns about the "
       "model",
       kCameras, false, NULL},
      STR_AS("eye", "X,Y,Z", eye, "none", "camera position X,Y,Z [m] (--camera fixed)"),
      STR_AS("target", "X,Y,Z", target, "the centre of the model's bounding box",
          "point looked at X,Y,Z [m]; with --camera follow, the offset from "
          "the link"),
      STR_AS("follow", "LINK", follow, "the root link",
          "link the camera tracks (--camera follow or orbit)"),
      NUM("azimuth", azimuth, "deg", "60",
          "camera direction about z, from +x (front) towards +y (left)"),
      NUM("elevation", elevation, "deg", "20",
          "camera height angle above the horizontal"),
      NUM("distance", distance, "m", "fits the model in view",
          "camera distance from the target"),
      NUM("fov", fov, "deg", "40", "vertical field of view"),
      {"aa", SC_OPT_CHOICE, &a->aa, "", "3x for a still, fxaa for frames",
       "anti-aliasing: none, fxaa (edge blending), 2x/3x/4x supersampling", kAa,
       false, NULL},
      NUM("slope", slope_pct, "%", "0",
          "road grade, as `sidcar run --slope` and scenarios give it: the "
          "ground rises towards +x by this (tan(angle) * 100)"),
      NUM("ground-z", ground_z, "m", "the lowest point of the visuals",
          "ground height at x = 0"),
      NUM("grid", grid, "m", "a power of ten that suits the model",
          "ground grid spacing"),
      FLAG("no-ground", no_ground, "draw no ground"),
      FLAG("no-shadow", no_shadow, "draw no shadow"),
      FLAG("no-text", no_text, "draw no text (the title)"),
      FLAG("collision", collision,
           "draw the collision shapes instead of the visuals"),
      STR_AS("title", "TEXT", title, "the robot's name", "the text shown top left"),
      STR_AS("frames", "DIR", frames, "none",
          "turntable animation: PNG frames DIR/frame_000000.png, ..."),
      STR("video", video, "none",
          "turntable animation as a video through ffmpeg (FILE.mp4)"),
      NUM("duration", duration, "s", "one turn: 360 / --orbit-rate",
          "length of the animation"),
      NUM("fps", fps, "1/s", "30", "frames per second of the animation"),
      NUM("orbit-rate", orbit_rate, "deg/s", "30",
          "turntable speed of the camera"),
      {NULL, 0, NULL, NULL, NULL, NULL, NULL, false, NULL},
  };
  _Static_assert(sizeof table <= SC_MAX_OPTIONS * sizeof(scOption),
                 "option table larger than SC_MAX_OPTIONS");
  (void)cap;
  memcpy(opt, table, sizeof table);
  spec->name = "render";
  spec->usage = "sidcar render FILE.urdf (--output STILL.png | --frames DIR "
                "| --video FILE.mp4) [options]";
  spec->summary =
      "Draws the model's URDF visuals (boxes, cylinders, spheres, meshes:\n"
      "Collada, STL, OBJ, glTF through assimp, with their colours; URDF\n"
      "material colours) at rest, every joint at 0, off-screen (OSMesa: no\n"
      "display, no GPU), over a ground with a grid and the model's shadow;\n"
      "--collision draws the collision shapes instead. Meshes that are\n"
      "missing or unreadable are skipped with a warning, and so is a still\n"
      "where nothing could be drawn. --frames/--video make a turntable: the\n"
      "camera orbits the model. The same inputs give the same bytes.\n"
      "  sidcar render vehicles/car.urdf --output car.png\n"
      "Exit status: 0 done, 1 rendering or writing failed, 2 bad input,\n"
      "bad usage, or ffmpeg missing for --video.";
  spec->options = opt;
  spec->positional = positional;
  spec->max_positional = 1;
}

// The parent directory of `path` exists, and `path` is not a directory.
// For --output (a PNG written whole or not at all), it is not a special file
// (sidcar/output_file.h).
static bool check_output_path(const char *path, const char *option,
                              scError *err) {
  struct stat st;
  size_t len = strlen(path);
  if ((stat(path, &st) == 0 && S_ISDIR(st.st_mode)) || path[len - 1] == '/') {
    sc_error_set(err, "option --%s: '%s' is a directory, not a file name",
                 option, path);
    return false;
  }
  if (strcmp(option, "output") == 0 && !sc_output_check(path, option, err))
    return false;
  // The still is PNG data: a name that says another format would lie.
  const char *ext = strrchr(path, '.');
  if (strcmp(option, "output") == 0 &&
      (!ext || strchr(ext, '/') || strcasecmp(ext, ".png") != 0)) {
    sc_error_set(err, "option --output: '%s': the still is written as PNG; "
                      "give a name ending in .png", path);
    return false;
  }
  char dir[4096];
  const char *slash = strrchr(path, '/');
  if (!slash)
    return true;
  size_t n = (size_t)(slash - path);
  if (n == 0)
    return true;
  if (n >= sizeof dir) {
    sc_error_set(err, "option --%s: path is too long", option);
    return false;
  }
  memcpy(dir, path, n);
  dir[n] = 0;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    sc_error_set(err, "option --%s: directory '%s' does not exist", option,
                 dir);
    return false;
  }
  return true;
}

static void print_warning(void *user, const char *msg) {
  (void)user;
  fprintf(stderr, "sidcar render: warning: %s\n", msg);
}

// Checks the options against each other and fills the scene and the
// renderer's definition. Messages name the option.
static bool make_scene(scCommandSpec *spec, const RenderArgs *a,
                       const scModel *m, scRenderScene *s, scRendererDef *def,
                       scError *err) {
  bool animate = a->frames || a->video;
  if (!a->output && !animate) {
    sc_error_set(err, "give --output STILL.png, --frames DIR or --video "
                      "FILE (see sidcar render --help)");
    return false;
  }
  if (a->output && !check_output_path(a->output, "output", err))
    return false;
  if (a->video && !check_output_path(a->video, "video", err))
    return false;
  int w = 1280, h = 720;
  if (a->size && !sc_parse_size(a->size, &w, &h, err))
    return false;
  def->width = w;
  def->height = h;
  int aa = sc_options_given(spec, "aa") ? a->aa : animate ? kAaFxaa : kAa3;
  def->fxaa = aa == kAaFxaa;
  def->supersample = aa >= kAa2 ? aa - kAa2 + 2 : 1;

  scRenderCamera *c = &s->camera;
  if (sc_options_given(spec, "camera"))
    c->mode = (scCameraMode)a->camera;
  else if (a->eye)
    c->mode = SC_CAMERA_FIXED;
  else if (animate)
    c->mode = SC_CAMERA_ORBIT;
  else
    c->mode = a->follow ? SC_CAMERA_FOLLOW : SC_CAMERA_FRAME;
  if (c->mode == SC_CAMERA_FIXED && !a->eye) {
    sc_error_set(err, "option --camera fixed needs --eye X,Y,Z");
    return false;
  }
  if (a->eye && c->mode != SC_CAMERA_FIXED) {
    sc_error_set(err, "option --eye needs --camera fixed");
    return false;
  }
  if (a->eye && !sc_parse_vec3(a->eye, "eye", c->eye, err))
    return false;
  if (a->target && c->mode != SC_CAMERA_FIXED && c->mode != SC_CAMERA_FOLLOW) {
    sc_error_set(err, "option --target needs --camera fixed or follow");
    return false;
  }
  if (a->target && !sc_parse_vec3(a->target, "target", c->target, err))
    return false;
  c->link = -1;
  if (a->follow) {
    if (c->mode != SC_CAMERA_FOLLOW && c->mode != SC_CAMERA_ORBIT) {
      sc_error_set(err, "option --follow needs --camera follow or orbit");
      return false;
    }
    c->link = sc_model_link_index(m, a->follow);
    if (c->link < 0) {
      sc_error_set(err, "option --follow: the model has no link '%s'",
                   a->follow);
      return false;
    }
  } else if (c->mode == SC_CAMERA_FOLLOW) {
    c->link = 0;
  }
  if (sc_options_given(spec, "azimuth"))
    c->azimuth_deg = a->azimuth;
  if (sc_options_given(spec, "elevation")) {
    if (!(a->elevation > -90.0 && a->elevation < 90.0)) {
      sc_error_set(err,
                   "option --elevation must be between -90 and 90 deg "
                   "(got %g)",
                   a->elevation);
      return false;
    }
    c->elevation_deg = a->elevation;
  }
  if (sc_options_given(spec, "distance")) {
    if (!(a->distance > 0.0)) {
      sc_error_set(err, "option --distance must be > 0 (got %g)", a->distance);
      return false;
    }
    c->distance_m = a->distance;
  }
  if (sc_options_given(spec, "fov")) {
    if (!(a->fov > 1.0 && a->fov < 170.0)) {
      sc_error_set(err, "option --fov must be between 1 and 170 deg (got %g)",
                   a->fov);
      return false;
    }
    c->fov_deg = a->fov;
  }
  c->orbit_rate_deg_s = a->orbit_rate;
  if (animate && !(fabs(a->orbit_rate) <= 3600.0)) {
    sc_error_set(err, "option --orbit-rate must be within +-3600 deg/s");
    return false;
  }

  scRenderGround *g = &s->ground;
  g->show = !a->no_ground;
  g->shadow = !a->no_shadow;
  if (!(fabs(a->slope_pct) <= 100.0)) {
    sc_error_set(err, "option --slope must be within -100..100 %% (got %g)",
                 a->slope_pct);
    return false;
  }
  g->slope_rad = atan(a->slope_pct / 100.0);
  if (sc_options_given(spec, "grid")) {
    if (!(a->grid > 0.0)) {
      sc_error_set(err, "option --grid must be > 0 (got %g)", a->grid);
      return false;
    }
    g->grid_m = a->grid;
  }
  s->overlay.show_text = !a->no_text;
  s->overlay.title = a->title ? a->title : m->name;
  if (animate) {
    if (!(a->fps > 0.0 && a->fps <= 240.0)) {
      sc_error_set(err, "option --fps must be > 0 and <= 240 (got %g)", a->fps);
      return false;
    }
    if (sc_options_given(spec, "duration") && !(a->duration > 0.0)) {
      sc_error_set(err, "option --duration must be > 0 (got %g)", a->duration);
      return false;
    }
  } else {
    static const char *const anim[] = {"duration", "fps", "orbit-rate"};
    for (size_t i = 0; i < sizeof anim / sizeof anim[0]; ++i) {
      if (sc_options_given(spec, anim[i])) {
        sc_error_set(err,
                     "option --%s belongs to an animation (--frames or "
                     "--video)",
                     anim[i]);
        return false;
      }
    }
  }
  return true;
}

// Ground and framing that depend on the model's extent: the ground under
// the lowest visual; a fixed camera's default target at the box centre;
// for a turntable one distance that fits the model from every side.
static bool settle_view(scRenderer *r, scCommandSpec *spec, const RenderArgs *a,
                        const scModel *m, bool animate, scRenderScene *s,
                        scError *err) {
  double lo[3], hi[3];
  bool bounded = sc_render_bounds(r, m, s->link_pose, m->nlink, lo, hi);
  if (sc_options_given(spec, "ground-z"))
    s->ground.height_m = a->ground_z;
  else if (bounded)
    // The ground, z = height + x tan(slope), just under the lowest
    // visual point over the model's length.
    s->ground.height_m = lo[2] - fmax(lo[0] * tan(s->ground.slope_rad),
                                      hi[0] * tan(s->ground.slope_rad));
  scRenderCamera *c = &s->camera;
  if (c->mode == SC_CAMERA_FIXED && !a->target) {
    for (int i = 0; i < 3; ++i)
      c->target[i] = bounded ? 0.5 * (lo[i] + hi[i]) : 0.0;
    double d = 0.0;
    for (int i = 0; i < 3; ++i)
      d += (c->eye[i] - c->target[i]) * (c->eye[i] - c->target[i]);
    if (!(d > 0.0)) {
      sc_error_set(err, "option --eye: the camera is at the point it looks "
                        "at; give --target");
      return false;
    }
  }
  if (animate && c->mode != SC_CAMERA_FIXED && !(c->distance_m > 0.0)) {
    double az = c->azimuth_deg, dist = 0.0;
    for (int k = 0; k < 24; ++k) {
      c->azimuth_deg = az + 15.0 * k;
      scRenderView v;
      if (!sc_render_view(r, s, &v, err))
        return false;
      double d = 0.0;
      for (int i = 0; i < 3; ++i)
        d += (v.eye[i] - v.target[i]) * (v.eye[i] - v.target[i]);
      dist = fmax(dist, sqrt(d));
    }
    c->azimuth_deg = az;
    c->distance_m = dist;
  }
  return true;
}

static int animate(const RenderArgs *a, scCommandSpec *spec, scRenderer *r,
                   scRenderScene *s, scError *err) {
  int w = sc_renderer_width(r), h = sc_renderer_height(r);
  scFrameWriterDef wd = sc_frame_writer_default_def(w, h);
  wd.frames_dir = a->frames;
  wd.video_path = a->video;
  wd.fps = a->fps;
  scFrameWriter *fw = sc_frame_writer_create(&wd, err);
  if (!fw) {
    if (a->video && strstr(err->message, "ffmpeg")) {
      sc_error_prefix(err, "--video");
      return SC_EXIT_USAGE;
    }
    return SC_EXIT_FAILED;
  }
  double rate = s->camera.orbit_rate_deg_s;
  double duration = sc_options_given(spec, "duration") ? a->duration
                    : rate != 0.0           ? 360.0 / fabs(rate)
                                            : 10.0;
  long n = (long)floor(duration * a->fps + 0.5);
  if (n < 1)
    n = 1;
  bool ok = true;
  for (long i = 0; i < n && ok; ++i) {
    s->overlay.time_s = (double)i / a->fps;
    ok = sc_render_frame(r, s, err) &&
         sc_frame_writer_push(fw, sc_renderer_pixels(r), err);
  }
  scError close_err = {{0}};
  bool closed = sc_frame_writer_close(fw, &close_err);
  if (ok && !closed)
    *err = close_err;
  if (!ok || !closed)
    return SC_EXIT_FAILED;
  fprintf(stderr, "sidcar render: %ld frames at %g frames/s%s%s%s%s\n", n,
          a->fps, a->frames ? " in " : "", a->frames ? a->frames : "",
          a->video ? ", video " : "", a->video ? a->video : "");
  return SC_EXIT_OK;
}

int sc_cmd_render(int argc, char **argv) {
  RenderArgs a;
  memset(&a, 0, sizeof a);
  a.fps = 30.0;
  a.orbit_rate = 30.0;
  scOption options[SC_MAX_OPTIONS];
  const char *positional[1] = {NULL};
  scCommandSpec spec;
  make_spec(&a, options, sizeof options, positional, &spec);
  int parsed = sc_options_parse_command(&spec, argc, argv);
  if (parsed >= 0) return parsed;
  scError err = {{0}};
  scModel *m = sc_cli_load_model(&spec, a.package_path);
  if (!m) return SC_EXIT_USAGE;
  // The loader's warnings about what is drawn (a mesh not found, a visual
  // dropped; with --collision, the collision shapes'). The others (masses)
  // concern a run; sidcar check lists them.
  const char *drawn_tag = a.collision ? "<collision>" : "<visual>";
  int other = 0;
  for (int i = 0; i < m->ndiag; ++i) {
    if (strstr(m->diag[i].message, drawn_tag))
      fprintf(stderr, "sidcar render: warning: %s\n", m->diag[i].message);
    else
      ++other;
  }
  if (other)
    fprintf(stderr,
            "sidcar render: %d more warning%s about simulating the "
            "model (see sidcar check)\n",
            other, other > 1 ? "s" : "");

  int rc = SC_EXIT_USAGE;
  scRenderer *r = NULL;
  scPose *pose = malloc((size_t)(m->nlink > 0 ? m->nlink : 1) * sizeof *pose);
  if (!pose) {
    sc_error_set(&err, "out of memory");
    rc = SC_EXIT_FAILED;
    goto done;
  }
  sc_model_link_poses_zero(m, pose);
  // --collision: the renderer draws the collision shapes as the visuals
  // (the same links, origins, sizes and meshes; no material colours).
  scModel shown = *m;
  if (a.collision) {
    shown.visual = m->collision;
    shown.nvisual = m->ncollision;
  }
  scRenderScene s = sc_render_scene_default(&shown, pose);
  scRendererDef def = sc_renderer_default_def();
  def.warn = print_warning;
  def.warn_unresolved = false; // the loader has said so
  if (!make_scene(&spec, &a, &shown, &s, &def, &err))
    goto done;
  rc = SC_EXIT_FAILED;
  r = sc_renderer_create(&def, &err);
  if (!r)
    goto done;
  bool anim = a.frames || a.video;
  rc = SC_EXIT_USAGE;
  if (!settle_view(r, &spec, &a, &shown, anim, &s, &err))
    goto done;
  rc = SC_EXIT_FAILED;
  if (a.output) {
    scPngSettings st = sc_png_default_settings();
    if (!sc_render_frame(r, &s, &err) ||
        !sc_png_write(a.output, sc_renderer_pixels(r), def.width, def.height,
                      (size_t)def.width * 3, &st, &err))
      goto done;
  } else if (!sc_render_frame(r, &s, &err)) { // the frames' first, to count
    goto done;
  }
  if (sc_renderer_drawn(r) == 0) {
    const char *what = a.collision ? "collision shapes" : "visuals";
    if (shown.nvisual == 0)
      fprintf(stderr, "sidcar render: warning: nothing drawn: the model has "
                      "no %s%s\n", what,
              a.collision ? "" : " (--collision draws the collision shapes)");
    else
      fprintf(stderr, "sidcar render: warning: nothing drawn: none of the "
                      "model's %d %s could be drawn (the warnings above say "
                      "why)\n", shown.nvisual, what);
  }
  rc = anim ? animate(&a, &spec, r, &s, &err) : SC_EXIT_OK;

done:
  if (rc != SC_EXIT_OK)
    fprintf(stderr, "sidcar render: %s\n", err.message);
  sc_renderer_free(r);
  free(pose);
  sc_model_free(m);
  return rc;
}
