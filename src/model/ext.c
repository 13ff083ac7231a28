// The table of sidcar: elements and what their parsers share (ext.h).
#include "ext.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"

typedef struct scExtKind {
  const char *name;
  scExtParse parse;
  scExtDescribe describe;
} scExtKind;

// Every sidcar: element; anything else with the prefix is an error (unless
// a program registered it: ext_registered.c).
static const scExtKind kExt[] = {
    {"sidcar:sid", sc_ext_sid, sc_ext_sid_describe},
    {"sidcar:bushing", sc_ext_bushing, sc_ext_bushing_describe},
    {"sidcar:loop", sc_ext_loop, sc_ext_loop_describe},
    {"sidcar:gear", sc_ext_gear, sc_ext_gear_describe},
    {"sidcar:drive", sc_ext_drive, sc_ext_drive_describe},
    {"sidcar:crank_torque", sc_ext_crank_torque, sc_ext_crank_torque_describe},
    {"sidcar:engine", sc_ext_engine, sc_ext_engine_describe},
    {"sidcar:tire", sc_ext_tire, sc_ext_tire_describe},
    {"sidcar:clutch", sc_ext_clutch, sc_ext_clutch_describe},
    {"sidcar:damper", sc_ext_damper, sc_ext_damper_describe},
    {"sidcar:shaft", sc_ext_shaft, sc_ext_shaft_describe},
    {"sidcar:brake", sc_ext_brake, sc_ext_brake_describe},
    {"sidcar:rotors", sc_ext_rotors, sc_ext_rotors_describe},
};
enum { kExtCount = sizeof kExt / sizeof kExt[0] };

bool sc_ext_load(scLoader *ld) {
  ld->syntax = SC_SYNTAX_SIDCAR;
  const scXmlElem *robot = ld->robot;
  for (int i = 0; i < robot->nchild; ++i) {
    const scXmlElem *e = robot->child[i];
    if (strncmp(e->name, "sidcar:", 7) != 0) continue;
    const scExtKind *kind = NULL;
    for (int k = 0; k < kExtCount; ++k)
      if (strcmp(e->name, kExt[k].name) == 0) kind = &kExt[k];
    if (!kind && sc_ext_registered_known(e->name)) {
      if (!sc_ext_registered_parse(ld, e)) return false;
      continue;
    }
    if (!kind) {
      char known[600] = "";
      for (int k = 0; k < kExtCount; ++k) {
        size_t used = strlen(known);
        snprintf(known + used, sizeof known - used, "%s%s", k ? ", " : "",
                 kExt[k].name);
      }
      sc_ext_registered_names(known, sizeof known);
      return sc_ld_error(ld, e->line, "unknown element <%.60s> (known: %s)",
                         e->name, known);
    }
    if (!kind->parse(ld, e)) return false;
  }
  return true;
}

void sc_model_describe_elements(const scModel *m, FILE *out) {
  for (int k = 0; k < kExtCount; ++k)
    if (kExt[k].describe) kExt[k].describe(m, out);
  sc_ext_registered_describe(m, out);
}

bool sc_ext_builtin(const char *element) {
  for (int k = 0; k < kExtCount; ++k)
    if (strcmp(element, kExt[k].name) == 0) return true;
  return false;
}

bool sc_ext_link(scLoader *ld, const scXmlElem *e, const char *ctx,
                 const char *attr, bool world_ok, int *out) {
  const char *v = sc_xml_attr(e, attr);
  if (!v)
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  int l = sc_names_find(&ld->link_ix, v);
  if (l >= 0) {
    *out = l;
    return true;
  }
  if (strcmp(v, "world") == 0) {
    if (world_ok) {
      *out = -1;
      return true;
    }
    return sc_ld_error(ld, e->line, "%s: '%s' must be a link, not the world"
                       " (the world can be link1)", ctx, attr);
  }
  return sc_ld_error(ld, e->line, "%s: '%s': unknown link '%.80s'", ctx, attr,
                     v);
}

bool sc_ext_joint(scLoader *ld, const scXmlElem *e, const char *ctx,
                  const char *attr, unsigned types, const char *what,
                  int *out) {
  const char *v = sc_xml_attr(e, attr);
  if (!v)
    return sc_ld_error(ld, e->line, "%s: missing attribute '%s'", ctx, attr);
  int j = sc_names_find(&ld->joint_ix, v);
  if (j < 0)
    return sc_ld_error(ld, e->line, "%s: '%s': unknown joint '%.80s'", ctx,
                       attr, v);
  scJointType t = ld->m->joint[j].type;
  if (!(types & SC_TYPE_BIT(t)))
    return sc_ld_error(ld, e->line, "%s: '%s': joint '%.80s' is %s; it must "
                       "be %s", ctx, attr, v, sc_joint_type_names[t], what);
  *out = j;
  return true;
}

bool sc_ext_name(scLoader *ld, const scXmlElem *e, const char *ctx,
                 const char *def, char **out) {
  const char *v = sc_xml_attr(e, "name");
  if (!v) v = def;
  if (!v)
    return sc_ld_error(ld, e->line, "%s: missing attribute 'name'", ctx);
  if (!*v) return sc_ld_error(ld, e->line, "%s: 'name' is empty", ctx);
  *out = sc_ld_strdup(ld, v);
  return *out != NULL;
}

scPose sc_ext_world(const scLoader *ld, int link, const scPose *f) {
  if (link < 0) return *f;
  return sc_pose_mul(&ld->pose0[link], f);
}

scPose sc_ext_in_link(const scLoader *ld, int link, const scPose *world) {
  if (link < 0) return *world;
  scPose inv = sc_pose_inverse(&ld->pose0[link]);
  return sc_pose_mul(&inv, world);
}

const char *sc_ext_link_name(const scLoader *ld, int link) {
  return link < 0 ? "world" : ld->m->link[link].name;
}

int sc_ext_body(const scLoader *ld, int link) {
  if (link < 0) return -1;
  int b = ld->m->link[link].body;
  return ld->m->body[b].is_world ? -1 : b;
}
