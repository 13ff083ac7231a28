// The sidcar commands. Each returns the process exit code:
// 0 success, 1 the run failed, 2 bad input or usage.
#ifndef SIDCAR_CLI_COMMANDS_H
#define SIDCAR_CLI_COMMANDS_H

enum { SC_EXIT_OK = 0, SC_EXIT_FAILED = 1, SC_EXIT_USAGE = 2 };

int sc_cmd_rig(int argc, char **argv);
int sc_cmd_fit(int argc, char **argv);
int sc_cmd_check(int argc, char **argv);
int sc_cmd_run(int argc, char **argv);
int sc_cmd_render(int argc, char **argv);
int sc_cmd_modes(int argc, char **argv);
int sc_cmd_sweep(int argc, char **argv);

/// sidcar run's option --NAME: 1 takes a value, 0 a flag, -1 no such
/// option (sidcar sweep checks a spec's run options with it).
int sc_cmd_run_option(const char *name);

#endif
