// Command-line parsing for sidcar's commands (see options.h).
#include "options.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

scOption *sc_options_find(scCommandSpec *spec, const char *name) {
  for (scOption *o = spec->options; o->name; ++o)
    if (strcmp(o->name, name) == 0) return o;
  return NULL;
}

bool sc_options_given(scCommandSpec *spec, const char *name) {
  scOption *o = sc_options_find(spec, name);
  return o && o->given;
}

int sc_options_parse_command(scCommandSpec *spec, int argc, char **argv) {
  scError err = {{0}};
  switch (sc_options_parse(spec, argc, argv, &err)) {
  case SC_PARSE_HELP:
    sc_options_print_help(spec, stdout);
    return 0;
  case SC_PARSE_ERROR:
    fprintf(stderr, "sidcar %s: %s\n", spec->name, err.message);
    return 2;
  case SC_PARSE_OK:
    break;
  }
  return -1;
}

static bool set_value(scOption *o, const char *text, scError *err) {
  char *end;
  switch (o->kind) {
  case SC_OPT_NUMBER: {
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != 0) {
      sc_error_set(err, "option --%s: '%s' is not a number", o->name, text);
      return false;
    }
    if (!isfinite(v)) {
      sc_error_set(err, "option --%s: '%s' is not a finite number", o->name,
                   text);
      return false;
    }
    *(double *)o->target = v;
    return true;
  }
  case SC_OPT_COUNT: {
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != 0 || errno == ERANGE || v < 0) {
      sc_error_set(err, "option --%s: '%s' is not a whole number >= 0",
                   o->name, text);
      return false;
    }
    *(long *)o->target = v;
    return true;
  }
  case SC_OPT_STRING:
    if (*text == 0) {
      sc_error_set(err, "option --%s: empty value", o->name);
      return false;
    }
    *(const char **)o->target = text;
    return true;
  case SC_OPT_CHOICE:
    for (int i = 0; o->choices[i]; ++i) {
      if (strcmp(o->choices[i], text) == 0) {
        *(int *)o->target = i;
        return true;
      }
    }
    sc_error_set(err, "option --%s: '%s' is not one of", o->name, text);
    for (int i = 0; o->choices[i]; ++i) {
      size_t used = strlen(err->message);
      snprintf(err->message + used, sizeof err->message - used, "%s%s",
               i ? ", " : " ", o->choices[i]);
    }
    return false;
  case SC_OPT_LIST: {
    scOptList *l = o->target;
    if (*text == 0) {
      sc_error_set(err, "option --%s: empty value", o->name);
      return false;
    }
    if (l->n >= SC_MAX_REPEATS) {
      sc_error_set(err, "option --%s: given more than %d times", o->name,
                   SC_MAX_REPEATS);
      return false;
    }
    l->v[l->n++] = text;
    return true;
  }
  case SC_OPT_FLAG:
    break;
  }
  sc_error_set(err, "option --%s: internal: bad kind", o->name);
  return false;
}

scParseResult sc_options_parse(scCommandSpec *spec, int argc, char **argv,
                               scError *err) {
  spec->positional_count = 0;
  bool only_positional = false;
  for (int i = 0; i < argc; ++i) {
    const char *arg = argv[i];
    if (only_positional || arg[0] != '-' || arg[1] == 0) {
      if (spec->positional_count >= spec->max_positional) {
        sc_error_set(err, "unexpected argument '%s' (see sidcar %s --help)",
                     arg, spec->name);
        return SC_PARSE_ERROR;
      }
      spec->positional[spec->positional_count++] = arg;
      continue;
    }
    if (strcmp(arg, "--") == 0) {
      only_positional = true;
      continue;
    }
    if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0)
      return SC_PARSE_HELP;
    if (arg[1] != '-') {
      sc_error_set(err, "unknown option '%s' (options are --NAME; see "
                        "sidcar %s --help)", arg, spec->name);
      return SC_PARSE_ERROR;
    }
    const char *name = arg + 2;
    const char *eq = strchr(name, '=');
    size_t name_len = eq ? (size_t)(eq - name) : strlen(name);
    scOption *o = NULL;
    for (scOption *c = spec->options; c->name; ++c) {
      if (strlen(c->name) == name_len && strncmp(c->name, name, name_len) == 0)
        o = c;
    }
    if (!o) {
      sc_error_set(err, "unknown option '--%.*s' (see sidcar %s --help)",
                   (int)name_len, name, spec->name);
      return SC_PARSE_ERROR;
    }
    if (o->given && o->kind != SC_OPT_LIST) {
      sc_error_set(err, "option --%s is given twice", o->name);
      return SC_PARSE_ERROR;
    }
    o->given = true;
    if (o->kind == SC_OPT_FLAG) {
      if (eq) {
        sc_error_set(err, "option --%s takes no value", o->name);
        return SC_PARSE_ERROR;
      }
      *(bool *)o->target = true;
      continue;
    }
    const char *value = eq ? eq + 1 : NULL;
    if (!value) {
      if (i + 1 >= argc) {
        sc_error_set(err, "option --%s needs a value", o->name);
        return SC_PARSE_ERROR;
      }
      value = argv[++i];
    }
    if (!set_value(o, value, err)) return SC_PARSE_ERROR;
  }
  return SC_PARSE_OK;
}

void sc_options_print_help(const scCommandSpec *spec, FILE *out) {
  fprintf(out, "usage: %s\n\n%s\n\noptions:\n", spec->usage, spec->summary);
  for (const scOption *o = spec->options; o->name; ++o) {
    char left[64];
    const char *meta = "";
    switch (o->kind) {
    case SC_OPT_NUMBER: meta = " X"; break;
    case SC_OPT_COUNT: meta = " N"; break;
    case SC_OPT_STRING: meta = " FILE"; break;
    case SC_OPT_LIST: meta = " X"; break;
    case SC_OPT_CHOICE: meta = " NAME"; break;
    case SC_OPT_FLAG: meta = ""; break;
    }
    char named[32];
    if (o->meta) snprintf(named, sizeof named, " %s", o->meta), meta = named;
    snprintf(left, sizeof left, "--%s%s", o->name, meta);
    fprintf(out, "  %-22s %s", left, o->help);
    if (o->unit && *o->unit) fprintf(out, " [%s]", o->unit);
    if (o->choices) {
      fprintf(out, " (");
      for (int i = 0; o->choices[i]; ++i)
        fprintf(out, "%s%s", i ? "|" : "", o->choices[i]);
      fprintf(out, ")");
    }
    fprintf(out, "; default: %s\n", o->default_text);
  }
  fprintf(out, "  %-22s %s\n", "--help", "print this help and exit");
}

bool sc_parse_vec3(const char *text, const char *option, double v[3],
                       scError *err) {
  char *end = NULL;
  const char *p = text;
  for (int i = 0; i < 3; ++i) {
    v[i] = strtod(p, &end);
    if (end == p || !isfinite(v[i]) || (i < 2 && *end != ',') ||
        (i == 2 && *end != 0)) {
      sc_error_set(err,
                   "option --%s: '%s' is not X,Y,Z (three numbers in "
                   "metres)",
                   option, text);
      return false;
    }
    p = end + 1;
  }
  return true;
}

bool sc_parse_size(const char *text, int *w, int *h, scError *err) {
  char *end = NULL;
  long a = strtol(text, &end, 10);
  long b = 0;
  bool ok = end != text && (*end == 'x' || *end == 'X');
  if (ok) {
    const char *p = end + 1;
    b = strtol(p, &end, 10);
    ok = end != p && *end == 0;
  }
  if (!ok || a < 16 || b < 16 || a > 8192 || b > 8192) {
    sc_error_set(err,
                 "option --size: '%s' is not WIDTHxHEIGHT with 16 to "
                 "8192 pixels a side",
                 text);
    return false;
  }
  *w = (int)a;
  *h = (int)b;
  return true;
}

