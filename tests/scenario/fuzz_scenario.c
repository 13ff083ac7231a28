// libFuzzer entry for the scenario (YAML) parser (built with
// -DSIDCAR_FUZZ=ON by tests/scenario/fuzz.sh): any bytes must give a
// scenario or one message "fuzz.yaml:LINE: ..." with LINE a line of the
// input, never a crash, a leak, a hang or undefined behaviour.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sidcar/scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  scError err = {{0}};
  scScenario *s = sc_scenario_load_string((const char *)data, size,
                                          "fuzz.yaml", &err);
  if (!s) {
    // "fuzz.yaml:LINE: what", LINE from 1 to the input's last line, and
    // one line of text. (At most one line per byte that ends a YAML line:
    // LF, CR, and the last bytes of NEL, LS, PS.)
    if (strncmp(err.message, "fuzz.yaml:", 10) != 0) abort();
    char *end;
    long line = strtol(err.message + 10, &end, 10);
    size_t lines = 1;
    for (size_t i = 0; i < size; ++i)
      lines += data[i] == '\n' || data[i] == '\r' || data[i] == 0x85 ||
               data[i] == 0xA8 || data[i] == 0xA9;
    if (end == err.message + 10 || strncmp(end, ": ", 2) != 0 || line < 1 ||
        (size_t)line > lines)
      abort();
    if (strchr(err.message, '\n')) abort();
    return 0;
  }
  // what a run reads: every input at and between its points
  for (size_t i = 0; i < s->ninput; ++i) {
    const scScenarioInput *in = &s->input[i];
    if (in->n < 1 || sc_scenario_find(s, in->name) != in) abort();
    for (size_t k = 0; k < in->n; ++k) {
      double rate;
      (void)sc_scenario_value(in, in->t[k], &rate);
      if (k > 0 && !(in->t[k] > in->t[k - 1])) abort();
      (void)sc_scenario_value(in, in->t[k] - 0.5, NULL);
    }
  }
  if (s->duration < 0 || s->dt < 0) abort();
  sc_scenario_free(s);
  return 0;
}
