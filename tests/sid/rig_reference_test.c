// `sidcar rig --scheme paper` against the output of the paper's appendix
// script (Scilab 6.1.1, shared/reference/sid-appendix): the forces must
// agree to round-off, 1e-9 of the peak force. Also: reruns are
// byte-identical, and the summary's loop energy is the reference's.
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "sidcar/rig.h"
#include "sidcar/table_file.h"
#include "test.h"

static char workdir[] = "/tmp/sidcar-rig-ref-XXXXXX";

static int run_rig(double hz, const char *csv, const char *png,
                   const char *summary) {
  double ll = 2.0 * M_PI;
  double k1 = (ll * 2.0) * (ll * 2.0) * 400.0; // the appendix's k1
  char cmd[2048];
  snprintf(cmd, sizeof cmd,
           "'%s' rig --freq %g --amp 0.1 --ramp 0.5 --duration 1 --rate 4096 "
           "--k %.17g --loss 0.4 --omega1 0.2 --omega2 1e-4 --stop-gap 0.03 "
           "--stop-coef 2e6 --scheme paper --output '%s' --plot '%s' "
           "--summary > '%s'",
           SIDCAR_EXE, hz, k1, csv, png, summary);
  return system(cmd);
}

static bool same_bytes(const char *a, const char *b) {
  FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
  bool same = fa && fb;
  while (same) {
    int ca = fgetc(fa), cb = fgetc(fb);
    if (ca != cb) same = false;
    if (ca == EOF || cb == EOF) break;
  }
  if (fa) fclose(fa);
  if (fb) fclose(fb);
  return same;
}

static double summary_value(const char *path, const char *key) {
  FILE *fp = fopen(path, "r");
  char line[512];
  double v = NAN;
  while (fp && fgets(line, sizeof line, fp)) {
    if (strncmp(line, key, strlen(key)) == 0) {
      v = strtod(line + strlen(key), NULL);
      break;
    }
  }
  if (fp) fclose(fp);
  return v;
}

static void check_frequency(double hz) {
  char csv[256], csv2[256], png[256], png2[256], sum[256], sum2[256],
      ref[512];
  snprintf(csv, sizeof csv, "%s/rig_%g.csv", workdir, hz);
  snprintf(csv2, sizeof csv2, "%s/rig_%g_again.csv", workdir, hz);
  snprintf(png, sizeof png, "%s/rig_%g.png", workdir, hz);
  snprintf(png2, sizeof png2, "%s/rig_%g_again.png", workdir, hz);
  snprintf(sum, sizeof sum, "%s/summary_%g.txt", workdir, hz);
  snprintf(sum2, sizeof sum2, "%s/summary_%g_again.txt", workdir, hz);
  snprintf(ref, sizeof ref, "%s/ref_%ghz.txt", SIDCAR_REFERENCE_DIR, hz);
  ENSURE(run_rig(hz, csv, png, sum) == 0);
  ENSURE(run_rig(hz, csv2, png2, sum2) == 0);
  ENSURE(same_bytes(csv, csv2));
  ENSURE(same_bytes(png, png2));
  ENSURE(same_bytes(sum, sum2));

  FILE *fp = fopen(csv, "r");
  char header[64] = {0};
  ENSURE(fp && fgets(header, sizeof header, fp));
  fclose(fp);
  ENSURE(strcmp(header, "t[s],x[m],v[m/s],f[N]\n") == 0);

  static const char *const ours_names[] = {"t", "x", "v", "f"};
  static const char *const ref_names[] = {"t", "x", "f"};
  scTable ours, theirs;
  scError err = {{0}};
  ENSURE(sc_table_read(csv, 4, ours_names, true, 2, &ours, &err));
  if (!sc_table_read(ref, 3, ref_names, true, 2, &theirs, &err)) {
    fprintf(stderr, "%s\n", err.message);
    ENSURE(!"reference file readable (is shared/ beside the clone?)");
  }
  ENSURE(ours.rows == 4095 && theirs.rows == 4095);
  double fmax = 0.0, dmax = 0.0;
  for (size_t i = 0; i < ours.rows; ++i) {
    const double *o = ours.value + 4 * i, *r = theirs.value + 3 * i;
    ENSURE(o[0] == r[0]);
    ENSURE_NEAR(o[1], r[1], 1e-15);
    if (fabs(r[2]) > fmax) fmax = fabs(r[2]);
    if (fabs(o[3] - r[2]) > dmax) dmax = fabs(o[3] - r[2]);
  }
  printf("  %g Hz: max |f - f_ref| = %.3g N = %.3g of max |f_ref|\n", hz,
         dmax, dmax / fmax);
  ENSURE(dmax <= 1e-9 * fmax);

  // The summary's loop energy is the loop area of the reference's own
  // rows over the same cycles (the reference README: 917.7, 917.0, 915.8 J
  // over the whole constant-amplitude half).
  double *t = malloc(theirs.rows * sizeof *t), *x = malloc(theirs.rows * sizeof *x),
         *f = malloc(theirs.rows * sizeof *f);
  for (size_t i = 0; i < theirs.rows; ++i) {
    t[i] = theirs.value[3 * i];
    x[i] = theirs.value[3 * i + 1];
    f[i] = theirs.value[3 * i + 2];
  }
  double ll = 2.0 * M_PI;
  scSidParams p = sc_sid_default((ll * 2.0) * (ll * 2.0) * 400.0, 0.4, 0.2);
  scRigSummary s;
  // The reference has no row for the last sample: analyse n-1 samples.
  ENSURE(sc_rig_analyze(&p, t, x, f, theirs.rows, 0.5, hz, &s, &err));
  double ours_energy = summary_value(sum, "loop energy [J]");
  ENSURE_REL(ours_energy, s.loop_energy, 1e-5);
  const double readme[] = {917.7, 917.0, 915.8};
  ENSURE_REL(ours_energy, readme[(int)(hz / 20.0) - 1], 0.002);
  free(t);
  free(x);
  free(f);
  sc_table_free(&ours);
  sc_table_free(&theirs);
}

static void test_appendix_20hz(void) { check_frequency(20.0); }
static void test_appendix_40hz(void) { check_frequency(40.0); }
static void test_appendix_60hz(void) { check_frequency(60.0); }

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  if (!mkdtemp(workdir)) return 2;
  RUN_TEST(test_appendix_20hz, filter);
  RUN_TEST(test_appendix_40hz, filter);
  RUN_TEST(test_appendix_60hz, filter);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", workdir);
  if (system(cmd) != 0) return 2;
  TEST_MAIN_END();
}
