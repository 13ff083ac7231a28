// Plots through gnuplot: sidcar writes data and a script, gnuplot draws.
#ifndef SIDCAR_CLI_GNUPLOT_H
#define SIDCAR_CLI_GNUPLOT_H

#include <stdbool.h>
#include <stdio.h>

#include "sidcar/error.h"

// Runs gnuplot on `script` (a complete gnuplot program). Fails with a clear
// message when gnuplot is not installed or reports an error.
bool sc_gnuplot_run(const char *script, scError *err);

// Writes `s` as a gnuplot single-quoted string literal ('' escapes ').
void sc_gnuplot_quote(FILE *out, const char *s);

#endif
