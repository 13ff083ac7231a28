// The saved state of a run (sidcar/sim_state.h): written into memory,
// checksummed, put in place whole (sidcar/output_file.h); read whole,
// checked (magic, checksum, what it was made from), then set into a
// freshly built sim: bodies, inputs, the settle's facts, each kind's bytes.
#include "sidcar/sim_state.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/output_file.h"
#include "sim_internal.h"

static const char kMagic[8] = {'S', 'I', 'D', 'C', 'A', 'R', 'S', 'T'};
static const uint32_t kFormat = 1;
// A state file larger than this is not one (the car's is a few kB).
static const size_t kMaxFile = (size_t)1 << 28;
enum { kMaxText = 1 << 16 }; // longest string in a state file [bytes]

struct scStateWriter {
  unsigned char *buf;
  size_t n, cap;
  bool failed; // out of memory
};

struct scStateReader {
  const unsigned char *p;
  size_t n, at;
  bool failed; // read past the end
};

// The file's checksum: 64-bit FNV-1a of n bytes.
static uint64_t checksum(const void *p, size_t n) {
  uint64_t h = UINT64_C(14695981039346656037);
  const unsigned char *b = p;
  for (size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= UINT64_C(1099511628211);
  }
  return h;
}

void sc_state_put(scStateWriter *w, const void *p, size_t n) {
  if (w->failed || n == 0) return;
  if (w->n + n > w->cap) {
    size_t cap = w->cap ? w->cap : 4096;
    while (cap < w->n + n) cap *= 2;
    unsigned char *b = sc_realloc(w->buf, cap, 1);
    if (!b) {
      w->failed = true;
      return;
    }
    w->buf = b;
    w->cap = cap;
  }
  memcpy(w->buf + w->n, p, n);
  w->n += n;
}

bool sc_state_get(scStateReader *r, void *p, size_t n) {
  if (r->failed || n > r->n - r->at) {
    r->failed = true;
    memset(p, 0, n);
    return false;
  }
  memcpy(p, r->p + r->at, n);
  r->at += n;
  return true;
}

// Every member of scSidState (sidcar/sid.h), in file order.
#define SID_FIELDS(X)                                                       \
  X(y) X(z) X(t) X(decay2) X(c_dt) X(c_omega1) X(c_omega2) X(c_e1)          \
  X(c_phi1) X(c_e2) X(c_phi2) X(c_visc) X(c_table_hint) X(started) X(rev)    \
  X(rest) X(ext) X(y_ext) X(dir) X(nrev) X(t_rev) X(half) X(arm)            \
  X(c_states) X(c_rate) X(c_weight) X(c_ladder_e) X(c_ladder_g) X(ev) X(ey)  \
  X(west)
#if defined(__LP64__) // the sizes on 64-bit Linux: a member added fails
_Static_assert(sizeof(scSidState) == 856,
               "scSidState changed: update SID_FIELDS (state.c)");
#endif

void sc_state_put_sid(scStateWriter *w, const scSidState *st) {
#define PUT_FIELD(f) SC_STATE_PUT(w, st->f);
  SID_FIELDS(PUT_FIELD)
#undef PUT_FIELD
}

bool sc_state_get_sid(scStateReader *r, scSidState *st) {
  bool ok = true;
#define GET_FIELD(f) ok = ok && SC_STATE_GET(r, st->f);
  SID_FIELDS(GET_FIELD)
#undef GET_FIELD
  return ok;
}

static void put_u32(scStateWriter *w, uint32_t v) { SC_STATE_PUT(w, v); }
static void put_u64(scStateWriter *w, uint64_t v) { SC_STATE_PUT(w, v); }
static void put_f64(scStateWriter *w, double v) { SC_STATE_PUT(w, v); }
static void put_text(scStateWriter *w, const char *t) {
  size_t n = t ? strlen(t) : 0;
  put_u32(w, (uint32_t)n);
  sc_state_put(w, t ? t : "", n);
}

static uint32_t get_u32(scStateReader *r) {
  uint32_t v;
  SC_STATE_GET(r, v);
  return v;
}
static uint64_t get_u64(scStateReader *r) {
  uint64_t v;
  SC_STATE_GET(r, v);
  return v;
}
static double get_f64(scStateReader *r) {
  double v;
  SC_STATE_GET(r, v);
  return v;
}
// A string of at most kMaxText bytes, NUL-terminated in *out (malloc'd);
// false past the end, for a longer one, or out of memory.
static bool get_text(scStateReader *r, char **out) {
  uint32_t n = get_u32(r);
  *out = NULL;
  if (r->failed || n > kMaxText || n > r->n - r->at) {
    r->failed = true;
    return false;
  }
  char *t = sc_calloc((size_t)n + 1, 1);
  if (!t) return false;
  sc_state_get(r, t, n);
  *out = t;
  return true;
}

// The options that change the state, in file order (every scSimOptions
// field but accel_steps: the acceleration history is empty at t = 0).
typedef struct OptionField {
  const char *name, *unit;
  size_t offset;
  char type; // 'd' double, 'b' bool, 'i' int
} OptionField;

#define OPT(f, t, u) {#f, u, offsetof(scSimOptions, f), t}
static const OptionField kOptions[] = {
    OPT(dt, 'd', "s"),
    {"gravity.x", "m/s^2", offsetof(scSimOptions, gravity), 'd'},
    {"gravity.y", "m/s^2", offsetof(scSimOptions, gravity) + sizeof(double),
     'd'},
    {"gravity.z", "m/s^2",
     offsetof(scSimOptions, gravity) + 2 * sizeof(double), 'd'},
    OPT(quickstep, 'b', "(--stepper)"), OPT(quickstep_iters, 'i', ""),
    OPT(settle_max_s, 'd', "s"), OPT(settle_speed, 'd', "m/s"),
    OPT(max_speed, 'd', "m/s"), OPT(max_rate, 'd', "rad/s"),
    OPT(erp, 'd', "(0: ODE's)"), OPT(cfm, 'd', "(0: ODE's)"),
    OPT(ground, 'b', "(--ground)"), OPT(slope_rad, 'd', "rad (--slope)"),
    OPT(contact_mu, 'd', "-"), OPT(contact_k, 'd', "N/m"),
    OPT(contact_c, 'd', "N s/m"),
};
#undef OPT
enum { kNumOptions = sizeof kOptions / sizeof kOptions[0] };

static double option_value(const scSimOptions *o, const OptionField *f) {
  const char *p = (const char *)o + f->offset;
  if (f->type == 'b') return *(const bool *)p ? 1.0 : 0.0;
  if (f->type == 'i') return (double)*(const int *)p;
  return *(const double *)p;
}

static void put_body(scStateWriter *w, dBodyID b) {
  const dReal *v[4] = {dBodyGetPosition(b), dBodyGetQuaternion(b),
                       dBodyGetLinearVel(b), dBodyGetAngularVel(b)};
  static const int len[4] = {3, 4, 3, 3};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < len[k]; ++i) put_f64(w, v[k][i]);
}

// The bodies (the number, then each one's flag and motion), the external
// torques and ODE's random seed: what load_bodies reads.
static void write_bodies(const scSim *s, scStateWriter *w) {
  put_u32(w, (uint32_t)s->model->nbody);
  for (int b = 0; b < s->model->nbody; ++b) {
    put_u32(w, s->body[b] ? 1u : 0u);
    if (s->body[b]) put_body(w, s->body[b]);
  }
  // External torques added before the settle act on until the first step.
  sc_state_put(w, s->ext_torque, (size_t)s->model->nbody * sizeof *s->ext_torque);
  // ODE's random numbers (QuickStep reorders its constraints with them).
  put_u64(w, (uint64_t)dRandGetSeed());
}

// Every kind's state, each named with its byte count: what load_kinds reads.
static void write_kinds(const scSim *s, scStateWriter *w) {
  int nsaved = 0;
  for (int k = 0; k < s->nkind; ++k) nsaved += s->kind[k].kind->save != NULL;
  put_u32(w, (uint32_t)nsaved);
  for (int k = 0; k < s->nkind; ++k) {
    const scSimKind *kind = s->kind[k].kind;
    if (!kind->save) continue;
    put_text(w, kind->name);
    size_t at = w->n;
    put_u64(w, 0); // the kind's byte count, filled in below
    size_t start = w->n;
    kind->save(s, s->kind[k].data, w);
    if (w->failed) return;
    uint64_t size = (uint64_t)(w->n - start);
    memcpy(w->buf + at, &size, sizeof size);
  }
}

// The state, without the checksum, into w.
static void write_state(const scSim *s, const scSimStateKey *key,
                        bool settled, scStateWriter *w) {
  sc_state_put(w, kMagic, sizeof kMagic);
  put_u32(w, kFormat);
  put_text(w, key->tool_version);
  put_text(w, key->model_hash);
  put_text(w, key->model_path);
  put_text(w, key->overrides);
  put_u32(w, kNumOptions);
  for (int i = 0; i < kNumOptions; ++i)
    put_f64(w, option_value(&s->opt, &kOptions[i]));
  put_u32(w, settled ? 1u : 0u);
  put_f64(w, s->settle_s);
  put_f64(w, s->settle_residual);
  put_f64(w, s->time);
  put_u64(w, (uint64_t)s->steps);
  put_u32(w, (uint32_t)s->ninput);
  for (int i = 0; i < s->ninput; ++i) {
    put_text(w, s->input_slot[i].def.name);
    put_f64(w, s->input[i]);
  }
  write_bodies(s, w);
  write_kinds(s, w);
}

bool sc_sim_state_write(const scSim *s, const scSimStateKey *key, bool settled,
                       const char *path, const char *option, scError *err) {
  scStateWriter w = {NULL, 0, 0, false};
  write_state(s, key, settled, &w);
  uint64_t sum = checksum(w.buf, w.n);
  put_u64(&w, sum);
  if (w.failed) {
    free(w.buf);
    sc_error_set(err, "option --%s: out of memory", option);
    return false;
  }
  scOutputFile f;
  bool ok = sc_output_open(&f, path, option, err);
  if (ok && fwrite(w.buf, 1, w.n, f.fp) != w.n) {
    sc_error_set(err, "option --%s: cannot write '%s': %s", option, path,
                 strerror(errno));
    sc_output_discard(&f);
    ok = false;
  } else if (ok) {
    ok = sc_output_commit(&f, err);
  }
  free(w.buf);
  return ok;
}

// The whole file into *buf (at most kMaxFile bytes).
static bool read_file(const char *path, const char *option,
                      unsigned char **buf, size_t *n, scError *err) {
  *buf = NULL;
  *n = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    sc_error_set(err, "option --%s: cannot read '%s': %s", option, path,
                 strerror(errno));
    return false;
  }
  size_t cap = 0;
  for (;;) {
    if (*n == cap) {
      if (cap >= kMaxFile) {
        sc_error_set(err, "option --%s: '%s' is larger than %zu bytes: not "
                          "a sidcar state", option, path, kMaxFile);
        break;
      }
      cap = cap ? 2 * cap : 65536;
      unsigned char *b = sc_realloc(*buf, cap, 1);
      if (!b) {
        sc_error_set(err, "option --%s: out of memory", option);
        break;
      }
      *buf = b;
    }
    size_t got = fread(*buf + *n, 1, cap - *n, fp);
    *n += got;
    if (got == 0) {
      if (ferror(fp)) {
        sc_error_set(err, "option --%s: cannot read '%s': %s", option, path,
                     strerror(errno));
        break;
      }
      fclose(fp);
      return true;
    }
  }
  fclose(fp);
  free(*buf);
  *buf = NULL;
  return false;
}

// Two numbers that differ, as short as shows the difference (%g, else
// all 17 digits).
static void number_pair(double x, double y, char a[40], char b[40]) {
  snprintf(a, 40, "%g", x);
  snprintf(b, 40, "%g", y);
  if (strcmp(a, b) != 0) return;
  snprintf(a, 40, "%.17g", x);
  snprintf(b, 40, "%.17g", y);
}

// Compares what the state was made from with this run; false with the
// first difference in err.
static bool check_key(scStateReader *r, const scSim *s,
                      const scSimStateKey *key, const char *what,
                      scError *err) {
  char *version = NULL, *hash = NULL, *model = NULL, *overrides = NULL;
  bool ok = false;
  if (!get_text(r, &version) || !get_text(r, &hash) ||
      !get_text(r, &model) || !get_text(r, &overrides))
    goto done;
  const char *want_version = key->tool_version ? key->tool_version : "";
  if (strcmp(version, want_version) != 0) {
    sc_error_set(err, "%s: made by sidcar %s, this is sidcar %s", what,
                 version, want_version);
    goto done;
  }
  const char *want_hash = key->model_hash ? key->model_hash : "";
  if (strcmp(hash, want_hash) != 0) {
    sc_error_set(err, "%s: made from another model ('%s', content hash "
                      "%s; %s has %s)", what, model, hash, key->model_path,
                 want_hash);
    goto done;
  }
  const char *want_ov = key->overrides ? key->overrides : "";
  if (strcmp(overrides, want_ov) != 0) {
    char a[600], b[600];
    snprintf(a, sizeof a, "%s", *overrides ? overrides : "none");
    snprintf(b, sizeof b, "%s", *want_ov ? want_ov : "none");
    for (char *c = a; *c; ++c) if (*c == '\n') *c = ' ';
    for (char *c = b; *c; ++c) if (*c == '\n') *c = ' ';
    sc_error_set(err, "%s: made with other overrides (--set %s; this run "
                      "--set %s)", what, a, b);
    goto done;
  }
  if (get_u32(r) != kNumOptions) goto done;
  for (int i = 0; i < kNumOptions; ++i) {
    double saved = get_f64(r), now = option_value(&s->opt, &kOptions[i]);
    if (r->failed) goto done;
    if (memcmp(&saved, &now, sizeof saved) != 0) {
      char a[40], b[40];
      number_pair(saved, now, a, b);
      sc_error_set(err, "%s: made with %s = %s %s, this run has %s", what,
                   kOptions[i].name, a, kOptions[i].unit, b);
      goto done;
    }
  }
  ok = true;
done:
  free(version);
  free(hash);
  free(model);
  free(overrides);
  return ok && !r->failed;
}

// The input vector: the same names, and the values this run set at t = 0
// (the state was settled with them).
static bool check_inputs(scStateReader *r, const scSim *s, const char *what,
                         scError *err) {
  uint32_t n = get_u32(r);
  if (r->failed) return false;
  if (n != (uint32_t)s->ninput) {
    sc_error_set(err, "%s: %u inputs, this model has %d", what, n,
                 s->ninput);
    return false;
  }
  for (int i = 0; i < s->ninput; ++i) {
    char *name = NULL;
    if (!get_text(r, &name)) return false;
    double v = get_f64(r);
    bool same_name = strcmp(name, s->input_slot[i].def.name) == 0;
    if (!r->failed && (!same_name || memcmp(&v, &s->input[i], sizeof v))) {
      char a[40], b[40];
      number_pair(v, s->input[i], a, b);
      if (same_name)
        sc_error_set(err, "%s: made with input %s = %s at t = 0, this run "
                          "sets %s (the scenario's or options' start values "
                          "differ)", what, name, a, b);
      else
        sc_error_set(err, "%s: input %d is '%s', this model's is '%s'",
                     what, i, name, s->input_slot[i].def.name);
      free(name);
      return false;
    }
    free(name);
  }
  return !r->failed;
}

// The quaternion q set exactly: dBodySetQuaternion normalises what it is
// given, and q, normalised by the step that made it, may move by an ulp
// when normalised again (then the run is no longer byte-identical). So
// when q itself does not come back, the quaternions within 2 ulps of it
// per component are tried for one that normalises to q. False when none
// does (the nearest, q normalised, is then set).
static bool set_quaternion_exact(dBodyID b, const double q[4]) {
  dQuaternion t = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, t);
  if (memcmp(dBodyGetQuaternion(b), t, sizeof t) == 0) return true;
  for (int code = 0; code < 625; ++code) { // 5^4 offsets in -2..2 ulps
    int c = code;
    for (int i = 0; i < 4; ++i, c /= 5) {
      t[i] = q[i];
      for (int k = c % 5 - 2; k != 0; k += k > 0 ? -1 : 1)
        t[i] = nextafter(t[i], k > 0 ? HUGE_VAL : -HUGE_VAL);
    }
    dBodySetQuaternion(b, t);
    const dReal *got = dBodyGetQuaternion(b);
    if (got[0] == q[0] && got[1] == q[1] && got[2] == q[2] && got[3] == q[3])
      return true;
  }
  dQuaternion back = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(b, back);
  return false;
}

// exact: each quaternion as saved, to the bit (a saved state's run must be
// the saving one's), else as ODE normalises it (the settle's snapshot: a
// few ulps do not matter to a search of the equilibrium).
static bool load_bodies(scStateReader *r, scSim *s, const char *what,
                        bool exact, scError *err) {
  uint32_t n = get_u32(r);
  if (r->failed) return false;
  if (n != (uint32_t)s->model->nbody) {
    sc_error_set(err, "%s: %u bodies, this model has %d", what, n,
                 s->model->nbody);
    return false;
  }
  for (int b = 0; b < s->model->nbody; ++b) {
    uint32_t present = get_u32(r);
    if (r->failed) return false;
    if (present != (s->body[b] ? 1u : 0u)) {
      sc_error_set(err, "%s: body %d is %s in the state, not in this "
                        "model", what, b, present ? "moving" : "fixed");
      return false;
    }
    if (!present) continue;
    double v[13];
    for (int i = 0; i < 13; ++i) v[i] = get_f64(r);
    if (r->failed) return false;
    for (int i = 0; i < 13; ++i)
      if (!isfinite(v[i])) {
        sc_error_set(err, "%s: body %d's state is not finite", what, b);
        return false;
      }
    dBodyID id = s->body[b];
    dBodySetPosition(id, v[0], v[1], v[2]);
    if (!exact) {
      dQuaternion q = {v[3], v[4], v[5], v[6]};
      dBodySetQuaternion(id, q);
    } else if (!set_quaternion_exact(id, v + 3)) { // not seen: the run would
      sc_error_set(err, "%s: body '%s': ODE does not take its quaternion "
                        "exactly (the run would not be the saved one's)",
                   what, s->model->link[s->model->body[b].root_link].name);
      return false;
    }
    dBodySetLinearVel(id, v[7], v[8], v[9]);
    dBodySetAngularVel(id, v[10], v[11], v[12]);
  }
  if (!sc_state_get(r, s->ext_torque,
                    (size_t)s->model->nbody * sizeof *s->ext_torque))
    return false;
  uint64_t seed = get_u64(r);
  if (r->failed) return false;
  dRandSetSeed((unsigned long)seed);
  return true;
}

static bool load_kinds(scStateReader *r, scSim *s, const char *what,
                       scError *err) {
  int nsaved = 0;
  for (int k = 0; k < s->nkind; ++k) nsaved += s->kind[k].kind->save != NULL;
  uint32_t n = get_u32(r);
  if (r->failed) return false;
  if (n != (uint32_t)nsaved) {
    sc_error_set(err, "%s: %u element kinds with a state, this run has %d",
                 what, n, nsaved);
    return false;
  }
  for (int k = 0; k < s->nkind; ++k) {
    const scSimKind *kind = s->kind[k].kind;
    if (!kind->save) continue;
    char *name = NULL;
    if (!get_text(r, &name)) return false;
    bool same = strcmp(name, kind->name) == 0;
    uint64_t size = get_u64(r);
    if (!r->failed && !same)
      sc_error_set(err, "%s: kind '%s' where this run has '%s'", what, name,
                   kind->name);
    free(name);
    if (r->failed || !same) return false;
    if (size > r->n - r->at) {
      r->failed = true;
      return false;
    }
    scStateReader kr = {r->p + r->at, (size_t)size, 0, false};
    bool ok = kind->load ? kind->load(s, s->kind[k].data, &kr) : false;
    if (!ok || kr.failed || kr.at != kr.n) {
      sc_error_set(err, "%s: the state of kind '%s' (%llu bytes) does not "
                        "fit this model's (%zu read)", what, kind->name,
                   (unsigned long long)size, kr.at);
      return false;
    }
    r->at += (size_t)size;
  }
  return true;
}

bool sc_sim_state_read(scSim *s, const scSimStateKey *key, const char *path,
                       const char *option, bool *settled, scError *err) {
  unsigned char *buf;
  size_t n;
  if (!read_file(path, option, &buf, &n, err)) return false;
  char what[4200];
  snprintf(what, sizeof what, "option --%s: '%s'", option, path);
  bool ok = false;
  scStateReader r = {buf, n, 0, false};
  char magic[sizeof kMagic];
  bool checked = false; // the checksum matched
  if (n < sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t)) {
    sc_error_set(err, "%s is truncated or not a sidcar state (%zu bytes)",
                 what, n);
    goto done;
  }
  if (!sc_state_get(&r, magic, sizeof magic) ||
      memcmp(magic, kMagic, sizeof kMagic) != 0) {
    sc_error_set(err, "%s is not a sidcar state (no SIDCARST magic)", what);
    goto done;
  }
  uint32_t format = get_u32(&r);
  if (r.failed || format != kFormat) {
    sc_error_set(err, "%s: state format %u, this sidcar reads %u", what,
                 format, kFormat);
    goto done;
  }
  uint64_t sum;
  memcpy(&sum, buf + n - sizeof sum, sizeof sum);
  if (sum != checksum(buf, n - sizeof sum)) {
    sc_error_set(err, "%s is truncated or corrupt (its checksum does not "
                      "match)", what);
    goto done;
  }
  r.n = n - sizeof sum;
  checked = true;
  if (!check_key(&r, s, key, what, err)) goto done;
  uint32_t was_settled = get_u32(&r);
  s->settle_s = get_f64(&r);
  s->settle_residual = get_f64(&r);
  s->time = get_f64(&r);
  s->steps = (long)get_u64(&r);
  if (r.failed) goto done;
  *settled = was_settled != 0;
  if (!check_inputs(&r, s, what, err) ||
      !load_bodies(&r, s, what, true, err) ||
      !load_kinds(&r, s, what, err))
    goto done;
  if (r.at != r.n) {
    sc_error_set(err, "%s: %zu bytes after the state", what, r.n - r.at);
    goto done;
  }
  ok = true;
done:
  if (!ok && checked && r.failed)
    sc_error_set(err, "%s does not fit this model (it ends early)", what);
  free(buf);
  return ok;
}

// ------------------------------------------------ in memory (the settle,
// the linearisation)

// The kinds' part only, or the bodies' too.
static unsigned char *snapshot(const scSim *s, bool bodies, size_t *size) {
  scStateWriter w = {NULL, 0, 0, false};
  if (bodies) write_bodies(s, &w);
  write_kinds(s, &w);
  if (w.failed) {
    free(w.buf);
    return NULL;
  }
  *size = w.n;
  return w.buf ? w.buf : sc_calloc(1, 1);
}

unsigned char *scs_snapshot_take(const scSim *s, size_t *size) {
  return snapshot(s, true, size);
}

bool scs_snapshot_restore(scSim *s, const unsigned char *snap, size_t size,
                          scError *err) {
  scStateReader r = {snap, size, 0, false};
  const char *what = "the settle's snapshot";
  if (!load_bodies(&r, s, what, false, err) ||
      !load_kinds(&r, s, what, err)) {
    if (!err->message[0])
      sc_error_set(err, "%s: could not be read back", what);
    return false;
  }
  return true;
}

unsigned char *scs_kinds_snapshot(const scSim *s, size_t *n) {
  return snapshot(s, false, n);
}

bool scs_kinds_put_back(scSim *s, const unsigned char *buf, size_t n) {
  scStateReader r = {buf, n, 0, false};
  scError err = {{0}};
  return load_kinds(&r, s, "the kinds' snapshot", &err) && !r.failed &&
         r.at == r.n;
}
