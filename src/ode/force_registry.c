// The per-step registry of force callbacks: a growable array of entries,
// applied in registration order, with names and channels for recorders.
#include <stdlib.h>
#include <string.h>

#include "sidcar/alloc.h"
#include "sidcar/force_registry.h"

typedef struct Entry {
  char *name;
  scForceFn fn;
  void *element;
  const scChannel *channels; // points into the element
  int nchannel;
  char **channel_names; // nchannel copies
  scChannelKind *kinds; // nchannel values
} Entry;

struct scForceRegistry {
  Entry *entries;
  int count, capacity;
};

static char *copy_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *c = sc_calloc(n, 1);
  if (c) memcpy(c, s, n);
  return c;
}

static void free_entry(Entry *e) {
  free(e->name);
  if (e->channel_names)
    for (int c = 0; c < e->nchannel; ++c) free(e->channel_names[c]);
  free(e->channel_names);
  free(e->kinds);
}

scForceRegistry *sc_force_registry_create(void) {
  return sc_calloc(1, sizeof(scForceRegistry));
}

void sc_force_registry_destroy(scForceRegistry *r) {
  if (!r) return;
  for (int i = 0; i < r->count; ++i) free_entry(&r->entries[i]);
  free(r->entries);
  free(r);
}

int sc_force_registry_add(scForceRegistry *r, const char *name, scForceFn fn,
                          void *element, const scChannel *channels,
                          int nchannel, const char *const *channel_names,
                          const scChannelKind *kinds) {
  if (!r || !name || !fn || nchannel < 0) return -1;
  if (nchannel > 0 && (!channels || !channel_names)) return -1;
  for (int c = 0; c < nchannel; ++c)
    if (!channel_names[c]) return -1;
  if (r->count == r->capacity) {
    int cap = r->capacity ? 2 * r->capacity : 8;
    Entry *grown = sc_realloc(r->entries, (size_t)cap, sizeof(Entry));
    if (!grown) return -1;
    r->entries = grown;
    r->capacity = cap;
  }
  Entry e;
  memset(&e, 0, sizeof e);
  e.fn = fn;
  e.element = element;
  e.channels = channels;
  e.nchannel = nchannel;
  e.name = copy_string(name);
  bool ok = e.name != NULL;
  if (ok && nchannel > 0) {
    e.channel_names = sc_calloc((size_t)nchannel, sizeof(char *));
    e.kinds = sc_calloc((size_t)nchannel, sizeof(scChannelKind));
    ok = e.channel_names && e.kinds;
    for (int c = 0; ok && c < nchannel; ++c) {
      e.channel_names[c] = copy_string(channel_names[c]);
      ok = e.channel_names[c] != NULL;
      e.kinds[c] = kinds ? kinds[c] : SC_CHANNEL_LINEAR;
    }
  }
  if (!ok) {
    free_entry(&e);
    return -1;
  }
  r->entries[r->count] = e;
  return r->count++;
}

static void axis_sid_fn(void *element, double dt) {
  sc_ode_axis_sid_apply(element, dt);
}

static void bushing_fn(void *element, double dt) {
  sc_ode_bushing_apply(element, dt);
}

int sc_force_registry_add_axis_sid(scForceRegistry *r, const char *name,
                                   scOdeAxisSid *e) {
  if (!e) return -1;
  static const char *const names[1] = {"x"};
  scChannelKind kind = e->slider ? SC_CHANNEL_LINEAR : SC_CHANNEL_ANGULAR;
  return sc_force_registry_add(r, name, axis_sid_fn, e, &e->channel, 1, names,
                               &kind);
}

int sc_force_registry_add_bushing(scForceRegistry *r, const char *name,
                                  scOdeBushing *b) {
  if (!b) return -1;
  static const char *const names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  static const scChannelKind kinds[6] = {
      SC_CHANNEL_LINEAR,  SC_CHANNEL_LINEAR,  SC_CHANNEL_LINEAR,
      SC_CHANNEL_ANGULAR, SC_CHANNEL_ANGULAR, SC_CHANNEL_ANGULAR};
  return sc_force_registry_add(r, name, bushing_fn, b, b->channel, 6, names,
                               kinds);
}

void sc_force_registry_apply(scForceRegistry *r, double dt) {
  for (int i = 0; i < r->count; ++i)
    r->entries[i].fn(r->entries[i].element, dt);
}

static const Entry *entry(const scForceRegistry *r, int i) {
  return (r && i >= 0 && i < r->count) ? &r->entries[i] : NULL;
}

int sc_force_registry_count(const scForceRegistry *r) {
  return r ? r->count : 0;
}

const char *sc_force_registry_name(const scForceRegistry *r, int i) {
  const Entry *e = entry(r, i);
  return e ? e->name : NULL;
}

int sc_force_registry_channel_count(const scForceRegistry *r, int i) {
  const Entry *e = entry(r, i);
  return e ? e->nchannel : 0;
}

const char *sc_force_registry_channel_name(const scForceRegistry *r, int i,
                                           int c) {
  const Entry *e = entry(r, i);
  return (e && c >= 0 && c < e->nchannel) ? e->channel_names[c] : NULL;
}

scChannelKind sc_force_registry_channel_kind(const scForceRegistry *r, int i,
                                             int c) {
  const Entry *e = entry(r, i);
  return (e && c >= 0 && c < e->nchannel) ? e->kinds[c] : SC_CHANNEL_LINEAR;
}

const scChannel *sc_force_registry_channel(const scForceRegistry *r, int i,
                                           int c) {
  const Entry *e = entry(r, i);
  return (e && c >= 0 && c < e->nchannel) ? &e->channels[c] : NULL;
}
