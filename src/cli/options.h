// Table-driven command-line options: one table both parses and documents
// a command, so --help always lists every option with its unit and default.
#ifndef SIDCAR_CLI_OPTIONS_H
#define SIDCAR_CLI_OPTIONS_H

#include <stdbool.h>
#include <stdio.h>

#include "sidcar/error.h"

typedef enum scOptKind {
  SC_OPT_NUMBER, // double, finite
  SC_OPT_COUNT,  // long, >= 0 integer
  SC_OPT_STRING, // const char *
  SC_OPT_CHOICE, // int index into choices
  SC_OPT_FLAG,   // bool, takes no value
  SC_OPT_LIST,   // scOptList, repeatable: every value in order
} scOptKind;

// Room for a command's option table (checked at compile time).
enum { SC_MAX_OPTIONS = 64 };

// The values of a repeatable option (argv's own strings).
enum { SC_MAX_REPEATS = 64 };
typedef struct scOptList {
  int n;
  const char *v[SC_MAX_REPEATS];
} scOptList;

typedef struct scOption {
  const char *name;           // "k" for --k
  scOptKind kind;
  void *target;               // double*, long*, const char**, int*, bool*,
                              // scOptList*
  const char *unit;           // "N/m", "s", "" for none
  const char *default_text;   // "required", "0", "secant", ...
  const char *help;           // one line
  const char *const *choices; // NULL-terminated, for SC_OPT_CHOICE
  bool given;                 // set by the parser
  const char *meta;           // the value's name in --help ("DIR", "LINK");
                              // NULL: X, N, FILE or NAME by the kind
} scOption;

typedef struct scCommandSpec {
  const char *name;    // "rig"
  const char *usage;   // "sidcar rig [options]"
  const char *summary; // what the command does, a few lines
  scOption *options;   // terminated by an entry with name == NULL
  const char **positional;  // receives positional arguments
  int max_positional;
  int positional_count;     // set by the parser
} scCommandSpec;

typedef enum scParseResult {
  SC_PARSE_OK,
  SC_PARSE_HELP,  // --help or -h was given
  SC_PARSE_ERROR, // message in err
} scParseResult;

scParseResult sc_options_parse(scCommandSpec *spec, int argc, char **argv,
                               scError *err);
void sc_options_print_help(const scCommandSpec *spec, FILE *out);

// The entry for --NAME, for checks like "given together".
scOption *sc_options_find(scCommandSpec *spec, const char *name);

// True if --NAME was on the command line.
bool sc_options_given(scCommandSpec *spec, const char *name);

// Parses a command's arguments: returns -1 to go on, or the exit code to
// return at once (0 after printing --help, 2 after printing the error as
// "sidcar NAME: message").
int sc_options_parse_command(scCommandSpec *spec, int argc, char **argv);

// Table rows for the common kinds of option.
#define SC_OPT_NUM(name, target, unit, def, help) \
  {name, SC_OPT_NUMBER, target, unit, def, help, NULL, false, NULL}
#define SC_OPT_STR(name, target, def, help) \
  {name, SC_OPT_STRING, target, "", def, help, NULL, false, NULL}
// A string option whose value is not a file: meta names it in --help.
#define SC_OPT_STR_AS(name, meta, target, def, help) \
  {name, SC_OPT_STRING, target, "", def, help, NULL, false, meta}

// "X,Y,Z" (three finite numbers) for --option; message names the option.
bool sc_parse_vec3(const char *text, const char *option, double v[3],
                   scError *err);
// "WIDTHxHEIGHT" for --size, 16 to 8192 pixels a side.
bool sc_parse_size(const char *text, int *w, int *h, scError *err);

#endif
