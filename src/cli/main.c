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
    {"fit", sc_cmd_fit,
     "fit SID parameters to measured sine tests or force histories"},
    {"check", sc_cmd_check, "validate a URDF model and summarise it"},
#ifdef SIDCAR_HAVE_SIM
    {"run", sc_cmd_run,
     "simulate a URDF model from static equilibrium; record channels"},
    {"sweep", sc_cmd_sweep,
     "run a design of experiments here or on Slurm; one merged table"},
#endif
#ifdef SIDCAR_HAVE_MODES
    {"modes", sc_cmd_modes,
     "rigid-body modes about the static equilibrium (frequency, damping)"},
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
  fprintf(out, "\n'sidcar <command> --help' (or 'sidcar help <command>') lists a command's options with "
               "units and defaults.\nexit codes: 0 success, 1 the run failed, "
               "2 bad input or usage.\n"
               "'sidcar --version' prints the version.\n");
}

static const Command *find_command(const char *name) {
  for (size_t i = 0; i < sizeof kCommands / sizeof kCommands[0]; ++i)
    if (strcmp(name, kCommands[i].name) == 0)
      return &kCommands[i];
  return NULL;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    print_help(stderr);
    return SC_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--version") == 0) {
    printf("sidcar %s\n", SIDCAR_VERSION);
    return SC_EXIT_OK;
  }
  if (strcmp(name, "help") == 0 && argc >= 3) {
    // sidcar help CMD: the same as sidcar CMD --help.
    if (argc > 3) {
      fprintf(stderr, "sidcar help: one command expected (see sidcar --help)\n");
      return SC_EXIT_USAGE;
    }
    const Command *cmd = find_command(argv[2]);
    if (cmd == NULL) {
      fprintf(stderr, "sidcar help: unknown command '%s' (see sidcar --help)\n",
              argv[2]);
      return SC_EXIT_USAGE;
    }
    char help_arg[] = "--help";
    char *args[] = {help_arg, NULL};
    return cmd->run(1, args);
  }
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 ||
      strcmp(name, "help") == 0) {
    print_help(stdout);
    return SC_EXIT_OK;
  }
  const Command *cmd = find_command(name);
  if (cmd != NULL)
    return cmd->run(argc - 2, argv + 2);
  fprintf(stderr, "sidcar: unknown command '%s' (see sidcar --help)\n", name);
  return SC_EXIT_USAGE;
}
