// The run recorder: channels.csv or channels.h5, and summary.json (see
// recorder.h).
#include "sidcar/recorder.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sidcar/file_hash.h"
#include "sidcar/format_g9.h"
#include "sidcar/hdf5_writer.h"
#include "sidcar/output_file.h"
#include "sidcar/sim_kind.h"

enum { kCsvBuffer = 256 * 1024 }; // bytes

// The ring of rows between the stepping thread and the writer: about
// 4 MiB (the car's 932 columns: 562 rows, 0.17 s of its run at a row every
// 20 steps of 30 us, more than channels.h5's creation, 0.1 s, which the
// writer does first), 16 to 4096 rows.
enum { kRingBytes = 4 << 20, kRingMin = 16, kRingMax = 4096 };
// The writer, once it has emptied the ring, sleeps until 32 rows are
// queued (or the finish): a wake a row cost the stepping thread more than
// the writing it moved (the woken writer preempting it on its own core:
// the car's CSV row 45-102 us on the stepper, every 16 rows 43-46, every
// 32 rows 5.0-6.0; global_car_bench, docs/benchmarks.md).
enum { kWakeRows = 32 };

// HDF5 as Debian builds it is not thread-safe: every call into it from a
// recorder (its writer thread, or the caller once that has ended) holds
// this lock, so that two recorders in one process (the benches) are
// serialised.
static pthread_mutex_t h5_lock = PTHREAD_MUTEX_INITIALIZER;

// The writer thread and its ring (under mu): the stepping thread reads
// and gathers a row into the ring's next free slot and queues it; the
// writer thread updates summary.json's statistics with it and formats
// and writes it (channels.csv's digits, channels.h5's chunks, and the
// creation of channels.h5 before the first), in order. A full ring makes
// the stepping thread wait (no row is dropped); the writer's first error
// is returned at the next row or at the finish, which joins the thread.
// channels.h5's rows end on the writer (the last chunks written, the
// datasets closed: sc_h5_end_rows, 0.01-0.02 s for the car) as soon as a
// planned run's last row is written, or at the finish's close, while the
// stepping thread goes on: with the rest of its run, then summary.json.
typedef struct Writer {
  pthread_t thread;
  bool started;          // the thread runs (else rows are written inline)
  pthread_mutex_t mu;
  pthread_cond_t more;   // rows queued, or closing
  pthread_cond_t space;  // slots freed, or failed
  double *ring;          // nslot rows of ncol values
  int nslot;
  int wake_rows;         // the writer is woken when this many are queued
  int head, queued;      // ring row `head` is written next; `queued` in use
  bool writer_waits, stepper_waits; // who may sleep on a condition
  bool closing, failed;
  bool finishing;        // closing for the finish: channels.h5's rows end
  scError error;         // the writer's first error
} Writer;

// A column as made: where its value lives, its name and description.
typedef struct Column {
  const double *src;  // where the value lives (stable during the run)
  const char *what;   // a description (HDF5's attribute), static text
  char name[160];     // element.channel[unit]
} Column;

// What a row reads and updates, an array a quantity, column after column:
// sequential, and the statistics' loop vectorised (the car's 932 values
// and their statistics: 3.5 us a row, docs/benchmarks.md).
typedef struct RowState {
  const double **src; // col[c].src, gathered into `row`
  double *row;        // this row's values
  double *first, *peak, *sumsq;
  double *max, *max_t, *min, *min_t; // signed extremes and when [s]
} RowState;

// A hinge or slider the rows read: its model index and ODE joint.
typedef struct ReadJoint {
  int j;
  bool hinge;
  dJointID id;
} ReadJoint;

struct scRecorder {
  const scSim *sim;
  char dir[4096];
  scOutputFile csv;     // channels.csv (SC_RECORD_CSV)
  scH5Writer *h5;       // channels.h5 (SC_RECORD_HDF5)
  Column *col;
  int ncol, cap;
  RowState st;          // the selected columns' sources and statistics
  double *stats_block;  // st's arrays, one allocation
  double *body_values;  // 10 per body: position, acceleration, quaternion
                        // w x y z; then 2 per joint: position, rate
  ReadJoint *joints;    // the hinges and sliders, in model order
  int njoints;
  double t_now;         // this row's time [s] (column t's source)
  double t_last;        // the last row's time [s]
  char *line;           // a row's text, written with one fwrite
  char *csv_buf;        // channels.csv's stdio buffer (kCsvBuffer)
  char h5_path[4200];   // channels.h5, made by the writer thread
  long planned;         // its rows, known in advance (0: not known)
  scRecordFormat format;
  long rows;            // rows recorded (stepping thread)
  long written;         // rows in the statistics (the writer's)
  Writer wr;
};

static bool add_column(scRecorder *r, const double *src, const char *what,
                       const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static bool add_column(scRecorder *r, const double *src, const char *what,
                       const char *fmt, ...) {
  if (r->ncol == r->cap) {
    int nc = r->cap ? 2 * r->cap : 64;
    Column *c = realloc(r->col, (size_t)nc * sizeof *c);
    if (!c) return false;
    r->col = c;
    r->cap = nc;
  }
  Column *c = &r->col[r->ncol++];
  memset(c, 0, sizeof *c);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->name, sizeof c->name, fmt, ap);
  va_end(ap);
  c->src = src;
  c->what = what;
  return true;
}

static const char *unit_x(scChannelKind k) { return k ? "rad" : "m"; }
static const char *unit_v(scChannelKind k) { return k ? "rad/s" : "m/s"; }
static const char *unit_f(scChannelKind k) { return k ? "N*m" : "N"; }

static bool make_columns(scRecorder *r) {
  const scForceRegistry *reg = sc_sim_forces(r->sim);
  bool ok = add_column(r, &r->t_now,
                       "simulated time from t = 0, the static equilibrium",
                       "t[s]");
  for (int i = 0; ok && i < sc_force_registry_count(reg); ++i) {
    const char *e = sc_force_registry_name(reg, i);
    for (int c = 0; ok && c < sc_force_registry_channel_count(reg, i); ++c) {
      const scChannel *ch = sc_force_registry_channel(reg, i, c);
      const char *n = sc_force_registry_channel_name(reg, i, c);
      scChannelKind k = sc_force_registry_channel_kind(reg, i, c);
      ok = add_column(r, &ch->x, "the channel's deflection", "%s.%s[%s]", e,
                      n, unit_x(k)) &&
           add_column(r, &ch->v, "the channel's deflection rate",
                      "%s.%s_rate[%s]", e, n, unit_v(k)) &&
           add_column(r, &ch->spring, "the channel's elastic (spring) force",
                      "%s.%s_spring[%s]", e, n, unit_f(k)) &&
           add_column(r, &ch->damping, "the channel's damping force",
                      "%s.%s_damping[%s]", e, n, unit_f(k)) &&
           add_column(r, &ch->total, "the channel's force, spring + damping",
                      "%s.%s_force[%s]", e, n, unit_f(k)) &&
           add_column(r, &ch->y, "SID's strain integral y of the channel",
                      "%s.%s_sid_y[%s*s]", e, n, unit_x(k));
    }
  }
  for (int i = 0; ok && i < sc_sim_probe_count(r->sim); ++i)
    ok = add_column(r, sc_sim_probe_source(r->sim, i),
                    "a quantity the element records (docs/run.md, Outputs)",
                    "%s", sc_sim_probe_name(r->sim, i));
  const scModel *m = sc_sim_model(r->sim);
  static const char axes[] = "xyz";
  for (int b = 0; ok && b < m->nbushing; ++b) {
    const scOdeBushing *bu = sc_sim_bushing(r->sim, b);
    for (int i = 0; ok && i < 3; ++i)
      ok = add_column(r, &bu->force_world[i],
                      "the bushing's force on its second link, world axes",
                      "%s.force_world_%c[N]", m->bushing[b].name, axes[i]);
    for (int i = 0; ok && i < 3; ++i)
      ok = add_column(r, &bu->torque_world[i],
                      "the bushing's torque on its second link about its "
                      "point, world axes",
                      "%s.torque_world_%c[N*m]", m->bushing[b].name, axes[i]);
    for (int i = 0; ok && i < 3; ++i)
      ok = add_column(r, &bu->point_world[i],
                      "the point the bushing's force acts at, world axes",
                      "%s.point_world_%c[m]", m->bushing[b].name, axes[i]);
  }
  r->body_values = calloc((size_t)m->nbody * 10 + (size_t)m->njoint * 2 + 1,
                          sizeof(double));
  r->joints = malloc(((size_t)m->njoint + 1) * sizeof *r->joints);
  if (!r->body_values || !r->joints) return false;
  static const char quat[] = "wxyz";
  for (int b = 0; ok && b < m->nbody; ++b) {
    if (m->body[b].is_world) continue;
    const char *n = m->link[m->body[b].root_link].name;
    for (int i = 0; ok && i < 3; ++i)
      ok = add_column(r, &r->body_values[10 * b + i],
                      "the body's centre of mass, world axes", "%s.com_%c[m]",
                      n, axes[i]);
    for (int i = 0; ok && i < 3; ++i)
      ok = add_column(r, &r->body_values[10 * b + 3 + i],
                      "the body's centre of mass acceleration, world axes, "
                      "the mean since the previous row",
                      "%s.acc_%c[m/s^2]", n, axes[i]);
  }
  // What any URDF has: each moving body's orientation (its root link's
  // frame, a unit quaternion) and each hinge's and slider's position and
  // rate; after the rest, so the columns above keep their places.
  for (int b = 0; ok && b < m->nbody; ++b) {
    if (m->body[b].is_world) continue;
    const char *n = m->link[m->body[b].root_link].name;
    for (int i = 0; ok && i < 4; ++i)
      ok = add_column(r, &r->body_values[10 * b + 6 + i],
                      "the body's orientation (its root link's frame), a "
                      "unit quaternion w, x, y, z",
                      "%s.quat_%c[-]", n, quat[i]);
  }
  double *jv = r->body_values + (size_t)m->nbody * 10;
  for (int j = 0; ok && j < m->njoint; ++j) {
    dJointID id = sc_sim_joint(r->sim, j);
    if (!id) continue;
    dJointType type = dJointGetType(id);
    if (type != dJointTypeHinge && type != dJointTypeSlider) continue;
    bool hinge = type == dJointTypeHinge;
    r->joints[r->njoints++] = (ReadJoint){j, hinge, id};
    ok = add_column(r, &jv[2 * j],
                    hinge ? "the hinge's angle, continuous over turns"
                          : "the slider's position",
                    "%s.position[%s]", m->joint[j].name, hinge ? "rad" : "m") &&
         add_column(r, &jv[2 * j + 1],
                    hinge ? "the hinge's rate" : "the slider's rate",
                    "%s.rate[%s]", m->joint[j].name, hinge ? "rad/s" : "m/s");
  }
  return ok;
}

// Each hinge's and slider's position and rate now. A hinge's angle is
// continuous: ODE's, in (-pi, pi], plus the whole turns that put it
// nearest the last row's angle moved on by the mean of the two rows' rates
// (exact for a steady acceleration; wrong only if the angle strays from
// that by half a turn between two rows).
static void read_joints(scRecorder *r, double t) {
  const scModel *m = sc_sim_model(r->sim);
  double *jv = r->body_values + (size_t)m->nbody * 10;
  for (int k = 0; k < r->njoints; ++k) {
    dJointID id = r->joints[k].id;
    int j = r->joints[k].j;
    if (!r->joints[k].hinge) {
      jv[2 * j] = dJointGetSliderPosition(id);
      jv[2 * j + 1] = dJointGetSliderPositionRate(id);
    } else {
      double raw = dJointGetHingeAngle(id), rate = dJointGetHingeAngleRate(id);
      if (r->rows > 0) {
        double guess = jv[2 * j] + 0.5 * (jv[2 * j + 1] + rate) * (t - r->t_last);
        raw += 2.0 * M_PI * round((guess - raw) / (2.0 * M_PI));
      }
      jv[2 * j] = raw;
      jv[2 * j + 1] = rate;
    }
  }
}

bool sc_recorder_glob(const char *pattern, const char *name) {
  // Iterative with one backtrack point: linear in practice.
  const char *star = NULL, *resume = NULL;
  while (*name) {
    if (*pattern == '*') {
      star = pattern++;
      resume = name;
    } else if (*pattern && *pattern != ',' &&
               (*pattern == '?' || *pattern == *name)) {
      ++pattern;
      ++name;
    } else if (star) {
      pattern = star + 1;
      name = ++resume;
    } else {
      return false;
    }
  }
  while (*pattern == '*') ++pattern;
  return *pattern == '\0' || *pattern == ',';
}

// The pattern after the one at p, or NULL after the last.
static const char *next_pattern(const char *p) {
  const char *comma = strchr(p, ',');
  return comma ? comma + 1 : NULL;
}

static bool matches_any(const char *patterns, const char *name) {
  for (const char *p = patterns; p; p = next_pattern(p))
    if (sc_recorder_glob(p, name)) return true;
  return false;
}

// Each pattern of `patterns` matches one of r's columns; else err names it.
static bool every_pattern_used(const scRecorder *r, const char *patterns,
                               scError *err) {
  for (const char *p = patterns; p; p = next_pattern(p)) {
    size_t len = strcspn(p, ",");
    bool used = false;
    for (int c = 0; !used && c < r->ncol; ++c)
      used = sc_recorder_glob(p, r->col[c].name);
    if (!used) {
      sc_error_set(err, "option --channels: '%.*s' matches no column (`sidcar "
                   "check FILE --channels` lists them)", (int)len, p);
      return false;
    }
  }
  return true;
}

// Keeps t[s] and the columns matching `patterns`.
static void select_columns(scRecorder *r, const char *patterns) {
  int keep = 1;
  for (int c = 1; c < r->ncol; ++c)
    if (matches_any(patterns, r->col[c].name)) r->col[keep++] = r->col[c];
  r->ncol = keep;
}

// A recorder's columns only, nothing opened (check_patterns, columns):
// false with "out of memory"; free_columns takes them away either way.
static bool columns_only(const scSim *sim, scRecorder *r, scError *err) {
  memset(r, 0, sizeof *r);
  r->sim = sim;
  if (make_columns(r)) return true;
  sc_error_set(err, "out of memory");
  return false;
}

static void free_columns(scRecorder *r) {
  free(r->col);
  free(r->body_values);
  free(r->joints);
  free(r->line);
  free(r->stats_block);
  free(r->st.src);
  free(r->wr.ring);
}

// The selected columns' row state (RowState): false when out of memory.
static bool make_row_state(scRecorder *r) {
  size_t n = (size_t)r->ncol;
  RowState *st = &r->st;
  st->src = malloc(n * sizeof *st->src);
  r->stats_block = calloc(8 * n, sizeof(double));
  if (!st->src || !r->stats_block) return false;
  double *a = r->stats_block; // eight arrays of n, one after the other
  st->row = a, a += n;
  st->first = a, a += n;
  st->peak = a, a += n;
  st->sumsq = a, a += n;
  st->max = a, a += n;
  st->max_t = a, a += n;
  st->min = a, a += n;
  st->min_t = a;
  for (size_t c = 0; c < n; ++c) st->src[c] = r->col[c].src;
  return true;
}

bool sc_recorder_check_patterns(const scSim *sim, const char *patterns,
                                scError *err) {
  if (!patterns || !*patterns) return true;
  scRecorder r;
  bool ok = columns_only(sim, &r, err) && every_pattern_used(&r, patterns, err);
  free_columns(&r);
  return ok;
}

scRecorder *sc_recorder_create(const scSim *sim, const char *dir,
                               scError *err) {
  return sc_recorder_create_selected(sim, dir, NULL, err);
}

scRecorder *sc_recorder_create_selected(const scSim *sim, const char *dir,
                                        const char *patterns, scError *err) {
  return sc_recorder_create_format(sim, dir, patterns, SC_RECORD_CSV, err);
}

const char *sc_recorder_file_name(scRecordFormat format) {
  return format == SC_RECORD_HDF5 ? "channels.h5" : "channels.csv";
}

static bool start_writer(scRecorder *r);

// channels.h5 with r's columns (their names and descriptions).
static bool open_h5(scRecorder *r, const char *path, scError *err) {
  const char **names = malloc((size_t)r->ncol * sizeof *names);
  const char **what = malloc((size_t)r->ncol * sizeof *what);
  if (!names || !what) {
    sc_error_set(err, "out of memory");
  } else {
    for (int c = 0; c < r->ncol; ++c) {
      names[c] = r->col[c].name;
      what[c] = r->col[c].what;
    }
    pthread_mutex_lock(&h5_lock);
    r->h5 = sc_h5_create_planned(path, "output", r->ncol, names, what,
                                 r->planned, err);
    pthread_mutex_unlock(&h5_lock);
  }
  free(names);
  free(what);
  return r->h5 != NULL;
}

scRecorder *sc_recorder_create_format(const scSim *sim, const char *dir,
                                      const char *patterns,
                                      scRecordFormat format, scError *err) {
  return sc_recorder_create_planned(sim, dir, patterns, format, 0, err);
}

scRecorder *sc_recorder_create_planned(const scSim *sim, const char *dir,
                                       const char *patterns,
                                       scRecordFormat format, long rows,
                                       scError *err) {
  scRecorder *r = calloc(1, sizeof *r);
  if (!r) {
    sc_error_set(err, "out of memory");
    return NULL;
  }
  r->sim = sim;
  r->planned = rows > 0 ? rows : 0;
  snprintf(r->dir, sizeof r->dir, "%s", dir);
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, sc_recorder_file_name(format));
  if (!make_columns(r)) {
    sc_error_set(err, "out of memory");
    sc_recorder_destroy(r);
    return NULL;
  }
  if (patterns && *patterns) {
    if (!every_pattern_used(r, patterns, err)) {
      sc_recorder_destroy(r);
      return NULL;
    }
    select_columns(r, patterns);
  }
  if (!make_row_state(r)) {
    sc_error_set(err, "out of memory");
    sc_recorder_destroy(r);
    return NULL;
  }
  r->format = format;
  if (format == SC_RECORD_HDF5) {
    // Made by the writer thread before its first row (its creation, 0.1 s
    // for the car, overlaps the steps); here when there is none.
    snprintf(r->h5_path, sizeof r->h5_path, "%s", path);
    if (!start_writer(r) && !open_h5(r, path, err)) {
      sc_recorder_destroy(r);
      return NULL;
    }
    return r;
  }
  if (!(r->line = malloc((size_t)r->ncol * (SC_G9_MAX + 1) + 2))) {
    sc_error_set(err, "out of memory");
    sc_recorder_destroy(r);
    return NULL;
  }
  if (!sc_output_open(&r->csv, path, "output", err)) {
    sc_recorder_destroy(r);
    return NULL;
  }
  // A buffer of about 20 of the car's rows (11 KB each): one write(2) a
  // buffer, not two a row as stdio's 4 KiB made it (a system call cost
  // 2-3 us on the development VM). Before the first output, as setvbuf
  // must be; stdio's own buffer if it fails.
  r->csv_buf = malloc(kCsvBuffer);
  if (r->csv_buf) setvbuf(r->csv.fp, r->csv_buf, _IOFBF, kCsvBuffer);
  for (int c = 0; c < r->ncol; ++c)
    fprintf(r->csv.fp, "%s%s", c ? "," : "", r->col[c].name);
  fputc('\n', r->csv.fp);
  start_writer(r); // (else the rows are written inline)
  return r;
}

int sc_recorder_columns(const scSim *sim, void (*fn)(void *user,
                                                     const char *name),
                        void *user, scError *err) {
  scRecorder r;
  bool ok = columns_only(sim, &r, err);
  for (int c = 0; ok && fn && c < r.ncol; ++c) fn(user, r.col[c].name);
  int n = ok ? r.ncol : -1;
  free_columns(&r);
  return n;
}

// The row's values from their sources into `row` (the stepping thread).
static void gather_row(const scRecorder *r, double *restrict row) {
  const double **src = r->st.src;
  for (int c = 0; c < r->ncol; ++c) row[c] = *src[c];
}

// The statistics of summary.json updated with a row (its time row[0], the
// column t[s]). Branch-free selects, so that the compiler vectorises the
// loop; the same results as the branches (a peak is replaced by |v| when
// larger or not finite: |v| <= DBL_MAX is false exactly for inf and NaN).
static void update_statistics(scRecorder *r, const double *restrict row) {
  RowState *st = &r->st;
  const int n = r->ncol;
  const double t = row[0];
  if (r->written == 0) {
    for (int c = 0; c < n; ++c) {
      st->first[c] = st->max[c] = st->min[c] = row[c];
      st->max_t[c] = st->min_t[c] = t;
    }
  }
  double *restrict peak = st->peak, *restrict sumsq = st->sumsq;
  double *restrict max = st->max, *restrict max_t = st->max_t;
  double *restrict min = st->min, *restrict min_t = st->min_t;
  for (int c = 0; c < n; ++c) {
    double v = row[c], a = fabs(v);
    peak[c] = (a > peak[c] || !(a <= DBL_MAX)) ? a : peak[c];
    bool up = v > max[c], down = v < min[c];
    max[c] = up ? v : max[c];
    max_t[c] = up ? t : max_t[c];
    min[c] = down ? v : min[c];
    min_t[c] = down ? t : min_t[c];
    sumsq[c] += v * v;
  }
  r->written++;
}

// channels.h5's rows ended (sc_h5_end_rows; true for the CSV).
static bool end_h5_rows(scRecorder *r, scError *err) {
  if (r->format != SC_RECORD_HDF5) return true;
  pthread_mutex_lock(&h5_lock);
  bool ok = sc_h5_end_rows(r->h5, err);
  pthread_mutex_unlock(&h5_lock);
  return ok;
}

// One row into the statistics and the file (the writer thread, or the
// stepping thread when there is none).
static bool write_row(scRecorder *r, const double *row, scError *err) {
  update_statistics(r, row);
  // channels.h5: exact doubles, buffered a chunk of rows.
  if (r->format == SC_RECORD_HDF5) {
    pthread_mutex_lock(&h5_lock);
    bool ok = sc_h5_row(r->h5, row, err);
    pthread_mutex_unlock(&h5_lock);
    return ok;
  }
  FILE *fp = r->csv.fp;
  char *end = r->line;
  for (int c = 0; c < r->ncol; ++c) {
    // "%.9g", several times faster than fprintf's (format_g9.h)
    if (c) *end++ = ',';
    end += sc_format_g9(row[c], end);
  }
  *end++ = '\n';
  fwrite(r->line, 1, (size_t)(end - r->line), fp);
  if (ferror(fp)) {
    sc_error_set(err, "cannot write %s: %s", r->csv.path, strerror(errno));
    return false;
  }
  return true;
}

// The writer thread: channels.h5 made first, then the queued rows written
// in order, a batch at a time, until closed, and channels.h5's rows ended
// after a planned run's last or for the finish; after an error it only
// empties the ring (the stepping thread returns the error at its next
// row, or the finish does).
static void *writer_thread(void *arg) {
  scRecorder *r = arg;
  Writer *w = &r->wr;
  scError e = {{0}};
  bool ok = r->format != SC_RECORD_HDF5 || open_h5(r, r->h5_path, &e);
  pthread_mutex_lock(&w->mu);
  for (;;) {
    if (!ok && !w->failed) {
      w->failed = true;
      w->error = e;
      if (w->stepper_waits) pthread_cond_signal(&w->space);
    }
    while (w->queued == 0 && !w->closing) {
      w->writer_waits = true;
      pthread_cond_wait(&w->more, &w->mu);
      w->writer_waits = false;
    }
    int n = w->queued;
    if (n == 0) break; // closing, and every row written
    int head = w->head;
    bool skip = w->failed;
    pthread_mutex_unlock(&w->mu);
    // The n rows from head on are the writer's until released below.
    for (int k = 0; ok && !skip && k < n; ++k)
      ok = write_row(r, w->ring + (size_t)((head + k) % w->nslot) *
                                      (size_t)r->ncol, &e);
    bool last = ok && !skip && r->planned > 0 && r->written == r->planned;
    pthread_mutex_lock(&w->mu);
    w->head = (head + n) % w->nslot;
    w->queued -= n;
    if (w->stepper_waits) pthread_cond_signal(&w->space);
    if (last) { // (no row can follow the plan's last)
      pthread_mutex_unlock(&w->mu);
      ok = end_h5_rows(r, &e);
      pthread_mutex_lock(&w->mu);
    }
  }
  bool end = ok && !w->failed && w->finishing;
  pthread_mutex_unlock(&w->mu);
  // (the stepping thread writes summary.json meanwhile: the statistics
  // are complete)
  if (end && !end_h5_rows(r, &e)) {
    pthread_mutex_lock(&w->mu);
    w->failed = true;
    w->error = e;
    pthread_mutex_unlock(&w->mu);
  }
  return NULL;
}

// Starts the writer thread; false (rows written inline) if it cannot be.
// SIGINT and SIGTERM are blocked in it, so that they reach the stepping
// thread (which stops the run) and never interrupt the writer's writes.
static bool start_writer(scRecorder *r) {
  Writer *w = &r->wr;
  size_t row_bytes = (size_t)r->ncol * sizeof(double);
  size_t n = kRingBytes / row_bytes;
  w->nslot = n < kRingMin ? kRingMin : n > kRingMax ? kRingMax : (int)n;
  w->wake_rows = kWakeRows < w->nslot ? kWakeRows : w->nslot;
  if (!(w->ring = malloc((size_t)w->nslot * row_bytes))) return false;
  if (pthread_mutex_init(&w->mu, NULL) != 0) return false;
  if (pthread_cond_init(&w->more, NULL) != 0) {
    pthread_mutex_destroy(&w->mu);
    return false;
  }
  if (pthread_cond_init(&w->space, NULL) != 0) {
    pthread_cond_destroy(&w->more);
    pthread_mutex_destroy(&w->mu);
    return false;
  }
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  w->started = pthread_create(&w->thread, NULL, writer_thread, r) == 0;
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (!w->started) {
    pthread_cond_destroy(&w->space);
    pthread_cond_destroy(&w->more);
    pthread_mutex_destroy(&w->mu);
  }
  return w->started;
}

// For the finish: the writer closing, and every queued row through the
// statistics (summary.json's figures complete; channels.h5's rows may
// still be ending): false with the writer's first error. (Nothing to do
// without a thread.)
static bool drain_writer(scRecorder *r, scError *err) {
  Writer *w = &r->wr;
  if (!w->started) return true;
  pthread_mutex_lock(&w->mu);
  w->finishing = w->closing = true;
  pthread_cond_signal(&w->more);
  while (w->queued > 0 && !w->failed) {
    w->stepper_waits = true;
    pthread_cond_wait(&w->space, &w->mu);
    w->stepper_waits = false;
  }
  bool ok = !w->failed;
  if (!ok && err) *err = w->error;
  pthread_mutex_unlock(&w->mu);
  return ok;
}

// Every queued row written, the thread joined: false with its first
// error. (Nothing to do without a thread.)
static bool stop_writer(scRecorder *r, scError *err) {
  Writer *w = &r->wr;
  if (!w->started) return true;
  pthread_mutex_lock(&w->mu);
  w->closing = true;
  pthread_cond_signal(&w->more);
  pthread_mutex_unlock(&w->mu);
  pthread_join(w->thread, NULL);
  w->started = false;
  pthread_cond_destroy(&w->space);
  pthread_cond_destroy(&w->more);
  pthread_mutex_destroy(&w->mu);
  if (!w->failed) return true;
  if (err) *err = w->error;
  return false;
}

bool sc_recorder_row(scRecorder *r, scError *err) {
  const scModel *m = sc_sim_model(r->sim);
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body[b].is_world) continue;
    double *bv = &r->body_values[10 * b];
    sc_sim_body_motion(r->sim, b, bv, NULL, bv + 3);
    scPose pose = sc_sim_link_pose(r->sim, m->body[b].root_link);
    for (int i = 0; i < 4; ++i) bv[6 + i] = pose.q[i];
  }
  double t = sc_sim_time(r->sim);
  read_joints(r, t);
  r->t_last = t;
  r->t_now = t;
  r->rows++;
  Writer *w = &r->wr;
  if (!w->started) {
    gather_row(r, r->st.row);
    return write_row(r, r->st.row, err);
  }
  pthread_mutex_lock(&w->mu);
  while (w->queued == w->nslot && !w->failed) {
    w->stepper_waits = true;
    pthread_cond_wait(&w->space, &w->mu);
    w->stepper_waits = false;
  }
  if (w->failed) {
    *err = w->error;
    pthread_mutex_unlock(&w->mu);
    return false;
  }
  int slot = (w->head + w->queued) % w->nslot;
  pthread_mutex_unlock(&w->mu);
  // The slot is the stepping thread's until it is queued.
  gather_row(r, w->ring + (size_t)slot * (size_t)r->ncol);
  pthread_mutex_lock(&w->mu);
  w->queued++;
  // (the plan's last row at once: the writer ends the rows)
  if (w->writer_waits && (w->queued >= w->wake_rows || r->rows == r->planned))
    pthread_cond_signal(&w->more);
  pthread_mutex_unlock(&w->mu);
  return true;
}

static void json_string(FILE *fp, const char *s) {
  fputc('"', fp);
  for (; s && *s; ++s) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') fprintf(fp, "\\%c", ch);
    else if (ch < 0x20) fprintf(fp, "\\u%04x", ch);
    else fputc(ch, fp);
  }
  fputc('"', fp);
}

// JSON has no NaN/Inf: write null.
static void json_number(FILE *fp, double v) {
  if (isfinite(v)) fprintf(fp, "%.9g", v);
  else fputs("null", fp);
}

// `key` (with its separator and quotes, e.g. ", \"max\": ") and a number.
static void json_key_number(FILE *fp, const char *key, double v) {
  fputs(key, fp);
  json_number(fp, v);
}


static double column_rms(const scRecorder *r, int c) {
  return r->rows ? sqrt(r->st.sumsq[c] / (double)r->rows) : 0.0;
}

// What summary.json says, outside its `measured` object, as attributes of
// channels.h5's root group: the run's, and its `channels` object as arrays
// beside `channels` (the names): `channel_static`, `channel_peak`, ...
// (exact doubles; byte-identical between runs). Arrays, not 7 attributes a
// dataset: 7 x 948 attributes cost the car's file a fifth of its writing.
static bool h5_summary(scRecorder *r, const scRunFacts *f, scError *err) {
  scH5Writer *w = r->h5;
  const scSim *s = r->sim;
  char hash[17];
  bool ok = sc_h5_attr_text(w, -1, "model", sc_sim_model(s)->path, err) &&
            sc_h5_attr_text(w, -1, "status", f->status, err) &&
            (!f->message ||
             sc_h5_attr_text(w, -1, "message", f->message, err)) &&
            sc_h5_attr_text(w, -1, "tool_name", "sidcar", err) &&
            sc_h5_attr_text(w, -1, "tool_version",
                            f->tool_version ? f->tool_version : "", err);
  sc_file_hash(sc_sim_model(s)->path, hash);
  ok = ok &&
       sc_h5_attr_text(w, -1, "model_file", sc_sim_model(s)->path, err) &&
       sc_h5_attr_text(w, -1, "model_file_fnv1a64", hash, err);
  if (ok && f->scenario_path) {
    sc_file_hash(f->scenario_path, hash);
    ok = sc_h5_attr_text(w, -1, "scenario_file", f->scenario_path, err) &&
         sc_h5_attr_text(w, -1, "scenario_file_fnv1a64", hash, err);
  }
  ok = ok &&
       sc_h5_attr_texts(w, -1, "options", f->argc, f->argv, err) &&
       sc_h5_attr_double(w, -1, "dt_s", f->dt_s, err) &&
       sc_h5_attr_double(w, -1, "duration_s", f->duration_s, err) &&
       sc_h5_attr_long(w, -1, "record_every", f->record_every, err) &&
       sc_h5_attr_long(w, -1, "settle_done", f->settled, err) &&
       sc_h5_attr_double(w, -1, "settle_simulated_s", f->settle_s, err) &&
       sc_h5_attr_double(w, -1, "settle_residual_speed", f->settle_speed,
                         err) &&
       sc_h5_attr_long(w, -1, "steps", sc_sim_steps(s), err) &&
       sc_h5_attr_double(w, -1, "simulated_time_s", sc_sim_time(s), err) &&
       sc_h5_attr_long(w, -1, "rows", r->rows, err);
  int n = r->ncol - 1;
  char **names = malloc((size_t)(n > 0 ? n : 1) * sizeof *names);
  double *v = malloc((size_t)(n > 0 ? n : 1) * 7 * sizeof *v);
  if (!names || !v) {
    free(names);
    free(v);
    sc_error_set(err, "out of memory");
    return false;
  }
  const RowState *st = &r->st;
  for (int c = 1; c <= n; ++c) {
    names[c - 1] = r->col[c].name;
    const double stat[7] = {st->first[c], st->peak[c], column_rms(r, c),
                            st->max[c], st->max_t[c], st->min[c],
                            st->min_t[c]};
    for (int k = 0; k < 7; ++k) v[(size_t)k * (size_t)n + (size_t)(c - 1)] =
        stat[k];
  }
  static const char *const keys[7] = {
      "channel_static", "channel_peak", "channel_rms", "channel_max",
      "channel_max_t", "channel_min", "channel_min_t"};
  ok = ok && sc_h5_attr_texts(w, -1, "channels", n, names, err);
  for (int k = 0; ok && k < 7; ++k)
    ok = sc_h5_attr_doubles(w, -1, keys[k], n, v + (size_t)k * (size_t)n,
                            err);
  free(names);
  free(v);
  return ok;
}

static void json_file(FILE *fp, const char *key, const char *path) {
  char hash[17];
  sc_file_hash(path, hash);
  fprintf(fp, ",\n  \"%s\": {\"path\": ", key);
  json_string(fp, path);
  fprintf(fp, ", \"fnv1a64\": ");
  json_string(fp, hash);
  fputc('}', fp);
}

bool sc_recorder_finish(scRecorder *r, const scRunFacts *f, scError *err) {
  // Every row through the statistics first (the writer's error, if any, is
  // the finish's); summary.json written while the writer ends
  // channels.h5's rows, then the thread joined.
  if (!drain_writer(r, err)) return false;
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.json", r->dir);
  scOutputFile js;
  if (!sc_output_open(&js, path, "output", err)) return false;
  FILE *fp = js.fp;
  const scSim *s = r->sim;
  double sim_s = sc_sim_time(s);
  fprintf(fp, "{\n  \"model\": ");
  json_string(fp, sc_sim_model(s)->path);
  fprintf(fp, ",\n  \"status\": ");
  json_string(fp, f->status);
  if (f->message) {
    fprintf(fp, ",\n  \"message\": ");
    json_string(fp, f->message);
  }
  fprintf(fp, ",\n  \"tool\": {\"name\": \"sidcar\", \"version\": ");
  json_string(fp, f->tool_version ? f->tool_version : "");
  fputc('}', fp);
  json_file(fp, "model_file", sc_sim_model(s)->path);
  if (f->scenario_path) json_file(fp, "scenario_file", f->scenario_path);
  fprintf(fp, ",\n  \"options\": [");
  for (int i = 0; i < f->argc; ++i) {
    fprintf(fp, "%s", i ? ", " : "");
    json_string(fp, f->argv[i]);
  }
  fputc(']', fp);
  if (f->noverrides > 0) {
    fprintf(fp, ",\n  \"overrides\": {");
    for (int i = 0; i < f->noverrides; ++i) {
      fprintf(fp, "%s", i ? ", " : "");
      json_string(fp, f->overrides[i].name);
      fprintf(fp, ": ");
      json_string(fp, f->overrides[i].value);
    }
    fputc('}', fp);
  }
  json_key_number(fp, ",\n  \"dt_s\": ", f->dt_s);
  json_key_number(fp, ",\n  \"duration_s\": ", f->duration_s);
  fprintf(fp, ",\n  \"record_every\": %ld", f->record_every);
  fprintf(fp, ",\n  \"settle\": {\"done\": %s, \"simulated_s\": ",
          f->settled ? "true" : "false");
  json_number(fp, f->settle_s);
  json_key_number(fp, ", \"residual_speed\": ", f->settle_speed);
  fputc('}', fp);
  fprintf(fp, ",\n  \"steps\": %ld,\n  \"simulated_time_s\": ", sc_sim_steps(s));
  json_number(fp, sim_s);
  fprintf(fp, ",\n  \"rows\": %ld", r->rows);
  fprintf(fp, ",\n  \"channels\": {");
  const RowState *st = &r->st;
  for (int c = 1; c < r->ncol; ++c) {
    fprintf(fp, "%s\n    ", c > 1 ? "," : "");
    json_string(fp, r->col[c].name);
    json_key_number(fp, ": {\"static\": ", st->first[c]);
    json_key_number(fp, ", \"peak\": ", st->peak[c]);
    json_key_number(fp, ", \"rms\": ", column_rms(r, c));
    json_key_number(fp, ", \"max\": ", st->max[c]);
    json_key_number(fp, ", \"max_t\": ", st->max_t[c]);
    json_key_number(fp, ", \"min\": ", st->min[c]);
    json_key_number(fp, ", \"min_t\": ", st->min_t[c]);
    fputc('}', fp);
  }
  fprintf(fp, "\n  }");
  // What depends on the machine and the moment: measured, apart.
  char host[256] = "";
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  json_key_number(fp, ",\n  \"measured\": {\n    \"load_wall_s\": ",
                  f->load_wall_s);
  json_key_number(fp, ",\n    \"settle_wall_s\": ", f->settle_wall_s);
  json_key_number(fp, ",\n    \"wall_time_s\": ", f->wall_s);
  json_key_number(fp, ",\n    \"real_time_factor\": ",
                  f->wall_s > 0.0 ? sim_s / f->wall_s : INFINITY);
  fprintf(fp, ",\n    \"host\": ");
  json_string(fp, host);
  fprintf(fp, "\n  }\n}\n");
  if (!stop_writer(r, err)) {
    sc_output_discard(&js);
    return false;
  }
  // The channels first, then the summary that describes them.
  bool ok;
  if (r->h5) {
    pthread_mutex_lock(&h5_lock);
    ok = h5_summary(r, f, err) && sc_h5_commit(r->h5, err);
    pthread_mutex_unlock(&h5_lock);
  } else {
    ok = sc_output_commit(&r->csv, err);
  }
  if (!ok) {
    sc_output_discard(&js);
    return false;
  }
  return sc_output_commit(&js, err);
}

void sc_recorder_destroy(scRecorder *r) {
  if (!r) return;
  stop_writer(r, NULL); // (not finished: its rows are discarded below)
  sc_output_discard(&r->csv);
  pthread_mutex_lock(&h5_lock);
  sc_h5_destroy(r->h5);
  pthread_mutex_unlock(&h5_lock);
  free_columns(r);
  free(r->csv_buf); // after the stream's close (setvbuf's rule)
  free(r);
}
