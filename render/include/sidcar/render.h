/// @file render.h
/// The off-screen renderer: draws a model's visuals at given link world
/// poses into an image, with no display and no GPU (OSMesa on Mesa's
/// llvmpipe), and writes PNG frames (libpng) on a worker thread, or pipes
/// them to ffmpeg for a video. Its own library, `sidcar_render`; the core
/// does not depend on it. Documented in docs/render.md.
///
/// Frames: the world frame is z up (URDF). Images are 8-bit RGB, rows top
/// to bottom, 3 * width bytes a row. The same inputs give the same bytes.
///
/// Typical use, once per frame that is due:
///
///     scRenderScene s = sc_render_scene_default(model, link_pose);
///     s.overlay.has_time = true;
///     s.overlay.time_s = t;
///     if (!sc_render_frame(r, &s, &err)) ...;
///     if (!sc_frame_writer_push(w, sc_renderer_pixels(r), &err)) ...;
#ifndef SIDCAR_RENDER_H
#define SIDCAR_RENDER_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/model.h"

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------------------
// Renderer

/// An OSMesa context with its own colour, depth and stencil buffers, and
/// the meshes it has loaded. Use one from one thread at a time.
typedef struct scRenderer scRenderer;

/// Called once for each problem that does not stop rendering (a mesh file
/// that is missing, unreadable or of a format not supported): the visual
/// is skipped.
typedef void (*scRenderWarnFn)(void *user, const char *message);

/// How to make a renderer.
typedef struct scRendererDef {
  int width;  ///< image width [px], 16 to 8192; default 1280
  int height; ///< image height [px], 16 to 8192; default 720
  /// Anti-aliasing by supersampling: the scene is drawn at this multiple
  /// of the size and box-filtered down (1 = off, up to 4). The best edges,
  /// at about supersample^2 the fill cost; default 1.
  int supersample;
  /// Anti-aliasing after drawing (FXAA-like edge blending on the CPU):
  /// nearly free next to supersampling; default true.
  bool fxaa;
  scRenderWarnFn warn; ///< NULL: warnings are dropped; default NULL
  void *warn_user;     ///< passed to warn
  /// Warn about mesh visuals whose mesh_path is NULL (the loader found no
  /// file; sidcar's loader has warned about those already); default true.
  bool warn_unresolved;
  /// llvmpipe's rasterizer threads, for the whole process: Mesa reads
  /// LP_NUM_THREADS once, when the first context is made, and this sets it
  /// then unless the environment has it already. 0: one fewer than the
  /// cores (at least 1), which leaves a core to the frame writer's worker
  /// (on 2 cores a run with PNG frames then costs 1.04x rendering alone
  /// instead of 1.44x; docs/render.md); default 0. Make the first renderer
  /// before starting threads that read the environment.
  int raster_threads;
  /// Draw the ground with llvmpipe's fragment shader (the reference)
  /// instead of on the CPU under the drawing (the same picture, within a
  /// level on average, at a fraction of the cost: docs/render.md); a
  /// camera below the ground gets the shader. Default false.
  bool ground_shader;
} scRendererDef;

/// 1280 x 720, supersample 1, fxaa on, no warning callback (and
/// warn_unresolved on).
scRendererDef sc_renderer_default_def(void);

/// Makes a renderer. NULL with a message on bad sizes or when OSMesa
/// cannot make a context.
scRenderer *sc_renderer_create(const scRendererDef *def, scError *err);

/// Sets llvmpipe's rasterizer threads for the process as
/// sc_renderer_create does (def->raster_threads): call it on the main
/// thread, before other threads run, when the first renderer is to be
/// made on another thread (it changes the environment).
void sc_renderer_set_raster_threads(const scRendererDef *def);

/// Frees a renderer and its context (NULL is fine).
void sc_renderer_free(scRenderer *r);

/// Image size [px].
int sc_renderer_width(const scRenderer *r);
/// The visuals the last sc_render_frame drew (0: none could be drawn).
int sc_renderer_drawn(const scRenderer *r);
int sc_renderer_height(const scRenderer *r);

/// The last frame: width * height * 3 bytes, RGB, top row first. Valid
/// until the next sc_render_frame or sc_renderer_free.
const unsigned char *sc_renderer_pixels(const scRenderer *r);

// ---------------------------------------------------------------------------
// Scene

typedef enum scCameraMode {
  /// Looks at the centre of the visuals' bounding box from azimuth and
  /// elevation; distance_m = 0 fits the whole box in view.
  SC_CAMERA_FRAME = 0,
  /// eye and target as given, in the world frame.
  SC_CAMERA_FIXED = 1,
  /// Tracks a link: the target is the link's origin plus `target` (world
  /// axes); the eye sits at azimuth, elevation and distance from it, so the
  /// camera moves with the link but does not turn with it.
  SC_CAMERA_FOLLOW = 2,
  /// As FRAME (or as FOLLOW when link >= 0), the azimuth advancing at
  /// orbit_rate_deg_s with the overlay's time.
  SC_CAMERA_ORBIT = 3,
} scCameraMode;

/// The camera: a pinhole with the world z axis up (y up when it looks
/// straight down or up). The image is width x height pixels; the vertical
/// field of view is fov_deg and the horizontal one follows from the aspect
/// ratio. Pixel (i, j), i to the right and j down from the top-left, covers
/// [i, i+1] x [j, j+1] of the image plane.
typedef struct scRenderCamera {
  scCameraMode mode;    ///< default SC_CAMERA_FRAME
  double fov_deg;       ///< vertical field of view, (1, 170) [deg]; default 40
  double eye[3];        ///< FIXED: camera position, world [m]
  double target[3];     ///< FIXED: the point looked at, world [m];
                        ///< FOLLOW: offset from the link origin [m]
  int link;             ///< FOLLOW: the link tracked (ORBIT: -1 = the
                        ///< bounding box centre); default -1
  double azimuth_deg;   ///< direction target to eye, about world z from
                        ///< +x [deg]; default 60 (front left)
  double elevation_deg; ///< above the horizontal, (-90, 90) [deg];
                        ///< default 20
  double distance_m;    ///< eye to target [m]; 0 fits the bounding box
                        ///< of the visuals in view; default 0
  double orbit_rate_deg_s; ///< ORBIT: azimuth rate [deg/s]; default 30
} scRenderCamera;

/// The ground: a plane with a grid fixed in the world, so that motion over
/// it shows. It rises along world +x with the road slope:
/// z = height_m + x tan(slope_rad).
typedef struct scRenderGround {
  bool show;        ///< draw it; default true
  double height_m;  ///< ground height at world x = 0 [m]; default 0
  double slope_rad; ///< road slope, (-1.4, 1.4) [rad]; default 0
  double grid_m;    ///< grid spacing [m]; 0: the power of ten that suits
                    ///< the model's size; default 0
  bool shadow;      ///< the model's shadow under an overhead light;
                    ///< default true
} scRenderGround;

/// A force drawn as an arrow from its point of action.
typedef struct scRenderArrow {
  double point[3]; ///< where it acts, world [m]
  double force[3]; ///< the force, world [N]
} scRenderArrow;

/// What is drawn over the scene. The text panel shows, top left, the
/// title, the time, the engine speed [rpm] and the vehicle speed [km/h],
/// each only when given.
typedef struct scRenderOverlay {
  bool show_text;             ///< the text panel; default true
  const char *title;          ///< first line (a model name); NULL: none
  bool has_time;              ///< show time_s; default false
  double time_s;              ///< simulated time [s]; also drives ORBIT
  bool has_engine_speed;      ///< show engine_speed_rad_s; default false
  double engine_speed_rad_s;  ///< crankshaft speed [rad/s], shown in rpm
  bool has_vehicle_speed;     ///< show vehicle_speed_m_s; default false
  double vehicle_speed_m_s;   ///< [m/s], shown in km/h
  bool has_gear;              ///< show gear; default false
  int gear;                   ///< the selected gear, 0 = neutral
  bool show_arrows;           ///< draw `arrow` (the toggle); default true
  const scRenderArrow *arrow; ///< narrow forces; drawn over the model
  int narrow;                 ///< number of arrows; default 0
  double arrow_m_per_n;       ///< arrow length per newton [m/N] (> 0);
                              ///< default 1e-3 (1 mm per N)
} scRenderOverlay;

/// Room for one line of the overlay's text panel.
#define SC_RENDER_LINE 160
/// Lines the panel can hold.
#define SC_RENDER_MAX_LINES 8

/// The text panel's lines, top to bottom, as drawn: the title, "t = 1.500
/// s", "engine 859 rpm", "speed 29.8 km/h", "gear 2" (or "neutral"),
/// "arrows: 1 m = 1.25e+04 N", each only where the overlay has it; their
/// number (at most SC_RENDER_MAX_LINES).
int sc_render_overlay_lines(const scRenderOverlay *o,
                            char lines[][SC_RENDER_LINE]);

/// One frame's input.
typedef struct scRenderScene {
  const scModel *model;    ///< visuals to draw; NULL draws only the
                           ///< ground and the overlay
  const scPose *link_pose; ///< world pose of every link (nlink entries)
  int nlink;               ///< entries in link_pose: model->nlink
  scRenderCamera camera;
  scRenderGround ground;
  scRenderOverlay overlay;
} scRenderScene;

/// The defaults above for `model` at `link_pose` (nlink = model->nlink).
scRenderScene sc_render_scene_default(const scModel *model,
                                      const scPose *link_pose);

/// The camera of a frame, resolved: what sc_render_frame looks through.
typedef struct scRenderView {
  double eye[3];     ///< camera position, world [m]
  double target[3];  ///< point at the image centre, world [m]
  double up[3];      ///< unit up direction, world
  double fov_deg;    ///< vertical field of view [deg]
  double near_m;     ///< near clipping distance [m]
  double far_m;      ///< far clipping distance [m]
  int width, height; ///< image size [px]
} scRenderView;

/// Draws a frame; the image is then in sc_renderer_pixels. Loads each mesh
/// the first time a model uses it (a missing or unreadable one is skipped
/// with a warning). False with a message on bad input (nlink that does not
/// match, non-finite poses, a camera out of range); the image is then
/// undefined.
bool sc_render_frame(scRenderer *r, const scRenderScene *s, scError *err);

/// sc_render_frame with the image written to `rgb` (width * height * 3
/// bytes, RGB, top row first) instead: a frame writer's slot
/// (sc_frame_writer_slot) takes it without a copy. sc_renderer_pixels is
/// left as it was.
bool sc_render_frame_into(scRenderer *r, const scRenderScene *s,
                          unsigned char *rgb, scError *err);

/// sc_render_frame_into with the image's rows `stride` bytes apart (at
/// least width * 3; the bytes between rows are left as they are): a frame
/// writer's slot, whose rows are the PNG's (sc_frame_writer_stride).
bool sc_render_frame_rows(scRenderer *r, const scRenderScene *s,
                          unsigned char *rgb, size_t stride, scError *err);

/// The view sc_render_frame would use for `s` (it loads meshes, as their
/// size counts in the framing).
bool sc_render_view(scRenderer *r, const scRenderScene *s, scRenderView *out,
                    scError *err);

/// Axis-aligned bounding box of the model's visuals at these poses, world
/// [m] (meshes that cannot be loaded do not count; with no visual to draw,
/// the box of the links' origins). False when there is nothing to bound
/// (no model or no links). Loads meshes as sc_render_frame does.
bool sc_render_bounds(scRenderer *r, const scModel *m, const scPose *pose,
                      int nlink, double lo[3], double hi[3]);

/// Pixel coordinates (x right, y down from the image's top-left corner)
/// of a world point seen through `v`. False if the point is behind the
/// camera.
bool sc_render_project(const scRenderView *v, const double world[3],
                       double pixel[2]);

// ---------------------------------------------------------------------------
// PNG

/// libpng's row filters (PNG_FILTER_*), or adaptive: libpng tries all five
/// on every row and keeps the best.
typedef enum scPngFilter {
  SC_PNG_FILTER_NONE = 0,
  SC_PNG_FILTER_SUB = 1,
  SC_PNG_FILTER_UP = 2,
  SC_PNG_FILTER_AVG = 3,
  SC_PNG_FILTER_PAETH = 4,
  SC_PNG_FILTER_ADAPTIVE = 5, ///< libpng's default
} scPngFilter;

/// The DEFLATE compressor of a PNG's image data.
typedef enum scPngDeflater {
  SC_PNG_LIBPNG = 0,     ///< libpng and its zlib: every filter, adaptive too
  SC_PNG_LIBDEFLATE = 1, ///< libdeflate (whole-buffer): the fixed filters
  SC_PNG_ISAL = 2,       ///< ISA-L's igzip (whole-buffer): the fixed filters
} scPngDeflater;

typedef struct scPngSettings {
  int level;          ///< compression level: 0..9 (libpng, libdeflate;
                      ///< libpng's default 6), 0..3 (ISA-L)
  scPngFilter filter; ///< row filter (libdeflate, ISA-L: not adaptive)
  scPngDeflater deflater; ///< default (0) libpng
} scPngSettings;

/// The settings chosen by measurement (docs/render.md): ISA-L's igzip at
/// its level 1, no row filter (on rendered car frames 3.3x faster than
/// libdeflate's fastest level, the file 15 % larger).
scPngSettings sc_png_default_settings(void);

/// libpng's own defaults: level 6, adaptive filtering.
scPngSettings sc_png_libpng_settings(void);

/// Encodes an RGB image (rows top first, `stride` bytes apart) into a
/// malloc'd buffer (*out, *len; free it). False with a message on failure.
bool sc_png_encode(const unsigned char *rgb, int width, int height,
                   size_t stride, const scPngSettings *settings,
                   unsigned char **out, size_t *len, scError *err);

/// Writes an RGB image to `path` whole or not at all (a temporary file
/// beside it, renamed into place).
bool sc_png_write(const char *path, const unsigned char *rgb, int width,
                  int height, size_t stride, const scPngSettings *settings,
                  scError *err);

// ---------------------------------------------------------------------------
// Frame writer

/// Writes frames DIR/frame_000000.png, frame_000001.png, ... in the order
/// they are pushed, PNG-encoded on a worker thread (a bounded queue: push
/// blocks while it is full), and/or pipes raw frames to ffmpeg for a video.
typedef struct scFrameWriter scFrameWriter;

typedef struct scFrameWriterDef {
  int width, height;      ///< frame size [px]; required
  const char *frames_dir; ///< directory for the PNGs (made if missing);
                          ///< NULL: no PNGs; default NULL
  const char *video_path; ///< video file through ffmpeg (the container
                          ///< from its extension); NULL: none; default NULL
  const char *ffmpeg;     ///< the ffmpeg program: a path, or a name looked
                          ///< up on PATH; default "ffmpeg"
  double fps;             ///< video frame rate [1/s]; default 30
  int queue_frames;       ///< frames that may wait for the worker, 1..64;
                          ///< default 4
  int first_index;        ///< number of the first frame file; default 0
  scPngSettings png;      ///< default sc_png_default_settings()
} scFrameWriterDef;

/// The defaults above, for a width x height frame.
scFrameWriterDef sc_frame_writer_default_def(int width, int height);

/// Makes the directory, starts the worker and (with video_path) ffmpeg.
/// NULL with a message on failure; when ffmpeg is not installed the
/// message says so (and how to get it).
scFrameWriter *sc_frame_writer_create(const scFrameWriterDef *def,
                                      scError *err);

/// Queues a copy of one frame (width * height * 3 bytes, RGB, top row
/// first). False with the worker's message once writing has failed.
bool sc_frame_writer_push(scFrameWriter *w, const unsigned char *rgb,
                          scError *err);

/// The same as push without the copy: the next free slot (waits while the
/// queue is full) to be filled with one frame, its rows
/// sc_frame_writer_stride bytes apart (sc_render_frame_rows draws so),
/// and handed over by sc_frame_writer_queue; NULL with the worker's
/// message once writing has failed. Between the two calls nothing else
/// may push.
unsigned char *sc_frame_writer_slot(scFrameWriter *w, scError *err);
/// The distance of a slot's rows [bytes]: width * 3 + 1 (each row is the
/// PNG's, its filter byte before it: compressed without a copy). The bytes
/// between rows are the writer's: leave them as they are.
size_t sc_frame_writer_stride(const scFrameWriter *w);
/// Queues the slot that sc_frame_writer_slot gave, filled.
void sc_frame_writer_queue(scFrameWriter *w);

/// Frames pushed so far.
long sc_frame_writer_count(const scFrameWriter *w);

/// Waits for the queue to drain, closes the video (waits for ffmpeg) and
/// frees the writer (NULL is fine). False with the first error that any
/// frame met. Every call of create needs one of close.
bool sc_frame_writer_close(scFrameWriter *w, scError *err);

#ifdef __cplusplus
}
#endif

#endif
