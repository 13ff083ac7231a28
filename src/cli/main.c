// sidcar: command dispatch.
#include <stdio.h>
#include <string.h>

#include "commands.h"

typedef struct Command {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} Command;

static const Command kCommands[] = {
    {"rig", sc_cmd_rig,
     "drive one SID element with an imposed displacement (test rig)"},
    {"check", sc_cmd_check, "validate a URDF model and summarise it"},
#ifdef SIDCAR_HAVE_SIM
    {"run", sc_cmd_run,
     "simulate a URDF model from static equilibrium; record channels"},
#endif
#ifdef SIDCAR_HAVE_RENDER
    {"render", sc_cmd_render, "draw a URDF model off-screen (PNG, video)"},
#endif
};

static void print_help(FILE *out) {
  fprintf(out,
          "usage: sidcar <command> [options]\n\n"
          "sidcar simulates vehicles as rigid multibody systems on ODE, with\n"
          "rubber elements modelled by Strain Integral Damping (SID).\n\n"
          "commands:\n");
  for (size_t i = 0; i < sizeof kCommands / sizeof kCommands[0]; ++i)
    fprintf(out, "  %-8s %s\n", kCommands[i].name, kCommands[i].summary);
  fprintf(out, "\n'sidcar <command> --help' lists a command's options with "
               "units and defaults.\nexit codes: 0 success, 1 the run failed, "
               "2 bad input or usage.\n");
}

int main(int argc, char **argv) {
  if (argc < 2) {
    print_help(stderr);
    return SC_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
      strcmp(name, "help") == 0) {
    print_help(stdout);
    return SC_EXIT_OK;
  }
  for (size_t i = 0; i < sizeof kCommands / sizeof kCommands[0]; ++i)
    if (strcmp(name, kCommands[i].name) == 0)
      return kCommands[i].run(argc - 2, argv + 2);
  fprintf(stderr, "sidcar: unknown command '%s' (see sidcar --help)\n", name);
  return SC_EXIT_USAGE;
}
