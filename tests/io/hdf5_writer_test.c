// The HDF5 writer (src/io/hdf5_writer.c), read back through HDF5's own C
// API: every value bit for bit (the awkward doubles included: -0, the
// smallest subnormal, the largest double, NaN, infinities), across the
// buffer's flushes and a partial last chunk; the names' mapping to groups
// and datasets; units; attributes; byte-identical files; and the
// all-or-nothing file (no temporary left, nothing where it failed).
#include "sidcar/hdf5_writer.h"
#include "test.h"

#include <dirent.h>
#include <float.h>
#include <hdf5.h>
#include <stdint.h>
#include <unistd.h>

static char g_dir[64];

static void path_in_dir(char *out, size_t size, const char *name) {
  snprintf(out, size, "%s/%s", g_dir, name);
}

// Names of files in g_dir holding ".tmp" (a writer's temporary).
static int temporaries(void) {
  DIR *d = opendir(g_dir);
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));)
    n += strstr(e->d_name, ".tmp") != NULL;
  if (d) closedir(d);
  return n;
}

enum { kCols = 5 };
static const char *const kNames[kCols] = {
    "t[s]", "mount_engine.z_force[N]", "a/b.x%y[m/s^2]", "time.rate[-]",
    "base.link.quat_w[-]"};
static const char *const kWhat[kCols] = {"time", "force", NULL, "a rate",
                                         NULL};
// Where each column lands (the header's mapping) and its unit.
static const char *const kPaths[kCols] = {
    "/time", "/mount_engine/z_force", "/a%2Fb/x%25y", "/%74ime/rate",
    "/base.link/quat_w"};
static const char *const kUnits[kCols] = {"s", "N", "m/s^2", "-", "-"};

// Row r, column c: every kind of double, different in every cell.
static double value(long r, int c) {
  static const double special[] = {-0.0, 4.9406564584124654e-324, DBL_MAX,
                                   -DBL_MAX, INFINITY, -INFINITY, DBL_MIN,
                                   1.0 / 3.0};
  if (c == 0) return 1e-3 * (double)r;
  if (c == 1 && r < 8) return special[r];
  if (c == 2 && r == 3) return NAN;
  return sin(0.37 * (double)r + (double)c) * pow(10.0, (double)(r % 40 - 20));
}

static bool same_bits(double a, double b) {
  uint64_t x, y;
  memcpy(&x, &a, 8);
  memcpy(&y, &b, 8);
  return x == y;
}

// Writes `rows` rows and the attributes into `name` of g_dir.
static bool write_file(const char *name, long rows, scError *err) {
  char path[128];
  path_in_dir(path, sizeof path, name);
  scH5Writer *w = sc_h5_create(path, "output", kCols, kNames, kWhat, err);
  if (!w) return false;
  bool ok = true;
  for (long r = 0; ok && r < rows; ++r) {
    double v[kCols];
    for (int c = 0; c < kCols; ++c) v[c] = value(r, c);
    ok = sc_h5_row(w, v, err);
  }
  char *opts[] = {"--format", "hdf5"};
  const double peaks[3] = {-0.0, DBL_MAX, 1.0 / 3.0};
  ok = ok && sc_h5_attr_text(w, -1, "status", "ok", err) &&
       sc_h5_attr_texts(w, -1, "options", 2, opts, err) &&
       sc_h5_attr_texts(w, -1, "none", 0, NULL, err) &&
       sc_h5_attr_double(w, -1, "dt_s", 1e-4, err) &&
       sc_h5_attr_long(w, -1, "rows", rows, err) &&
       sc_h5_attr_double(w, 1, "peak", DBL_MAX, err) &&
       sc_h5_attr_doubles(w, -1, "peaks", 3, peaks, err) &&
       sc_h5_commit(w, err);
  sc_h5_destroy(w);
  return ok;
}

static char *read_text_attr(hid_t obj, const char *key) {
  hid_t a = H5Aopen(obj, key, H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char *s = NULL;
  if (a < 0 || H5Aread(a, t, &s) < 0) s = NULL;
  char *copy = s ? strdup(s) : NULL;
  if (s) H5free_memory(s);
  H5Tclose(t);
  if (a >= 0) H5Aclose(a);
  return copy;
}

static double read_double_attr(hid_t obj, const char *key) {
  double v = NAN;
  hid_t a = H5Aopen(obj, key, H5P_DEFAULT);
  if (a >= 0) H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  if (a >= 0) H5Aclose(a);
  return v;
}

// Two flushes of the buffer (SC_H5_BUFFER_ROWS rows each), then a partial
// last chunk of 52 rows at the commit.
static void test_values_bit_exact(void) {
  scError err = {{0}};
  enum { kRows = 2 * SC_H5_BUFFER_ROWS + 52 };
  ENSURE(write_file("exact.h5", kRows, &err));
  ENSURE(temporaries() == 0);
  char path[128];
  path_in_dir(path, sizeof path, "exact.h5");
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  ENSURE(f >= 0);
  double *v = malloc(kRows * sizeof *v);
  int bad = 0;
  for (int c = 0; c < kCols; ++c) {
    hid_t d = H5Dopen2(f, kPaths[c], H5P_DEFAULT);
    ENSURE(d >= 0);
    hid_t s = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(s, &n, NULL);
    H5Sclose(s);
    ENSURE(n == kRows);
    // Stored as IEEE little-endian doubles, whatever the machine.
    hid_t type = H5Dget_type(d);
    ENSURE(H5Tequal(type, H5T_IEEE_F64LE) > 0);
    H5Tclose(type);
    ENSURE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >=
           0);
    for (long r = 0; r < kRows; ++r)
      if (!same_bits(v[r], value(r, c)) && bad++ < 5)
        fprintf(stderr, "%s row %ld: %.17g, wrote %.17g\n", kPaths[c], r,
                v[r], value(r, c));
    char *unit = read_text_attr(d, "units");
    char *column = read_text_attr(d, "column");
    char *what = read_text_attr(d, "description");
    bool names_ok = unit && strcmp(unit, kUnits[c]) == 0 && column &&
                    strcmp(column, kNames[c]) == 0 &&
                    (kWhat[c] ? what && strcmp(what, kWhat[c]) == 0 : !what);
    free(unit);
    free(column);
    free(what);
    if (c == 1) ENSURE(read_double_attr(d, "peak") == DBL_MAX);
    H5Dclose(d);
    ENSURE(names_ok);
  }
  free(v);
  char *status = read_text_attr(f, "status");
  bool status_ok = status && strcmp(status, "ok") == 0;
  free(status);
  ENSURE(status_ok);
  ENSURE(read_double_attr(f, "dt_s") == 1e-4);
  double peaks[3] = {0};
  hid_t a = H5Aopen(f, "peaks", H5P_DEFAULT);
  ENSURE(a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, peaks) >= 0);
  H5Aclose(a);
  ENSURE(same_bits(peaks[0], -0.0) && peaks[1] == DBL_MAX &&
         peaks[2] == 1.0 / 3.0);
  ENSURE(H5Fclose(f) >= 0);
  ENSURE(bad == 0);
}

static bool read_file(const char *path, char **data, long *size) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return false;
  fseek(fp, 0, SEEK_END);
  *size = ftell(fp);
  rewind(fp);
  *data = malloc((size_t)*size);
  bool ok = *data && fread(*data, 1, (size_t)*size, fp) == (size_t)*size;
  fclose(fp);
  return ok;
}

// The same calls give the same bytes (no time stamps in the file).
static void test_byte_identical(void) {
  scError err = {{0}};
  ENSURE(write_file("a.h5", 300, &err));
  sleep(1); // a time stamp, were there one, would differ
  ENSURE(write_file("b.h5", 300, &err));
  char pa[128], pb[128];
  path_in_dir(pa, sizeof pa, "a.h5");
  path_in_dir(pb, sizeof pb, "b.h5");
  char *a = NULL, *b = NULL;
  long na = 0, nb = 0;
  bool ok = read_file(pa, &a, &na) && read_file(pb, &b, &nb) && na == nb &&
            memcmp(a, b, (size_t)na) == 0;
  free(a);
  free(b);
  ENSURE(ok);
}

// No rows: a valid file of empty datasets.
static void test_no_rows(void) {
  scError err = {{0}};
  ENSURE(write_file("empty.h5", 0, &err));
  char path[128];
  path_in_dir(path, sizeof path, "empty.h5");
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  ENSURE(f >= 0);
  hid_t d = H5Dopen2(f, "/time", H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  hsize_t n = 1;
  H5Sget_simple_extent_dims(s, &n, NULL);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  ENSURE(n == 0);
}

// Failures: a message naming the file and what, no file, no temporary.
static void test_failures_leave_nothing(void) {
  scError err = {{0}};
  const char *twice[] = {"t[s]", "e.x[m]", "e.x[m/s]"};
  char path[128];
  path_in_dir(path, sizeof path, "twice.h5");
  scH5Writer *w = sc_h5_create(path, "output", 3, twice, NULL, &err);
  ENSURE(w == NULL);
  ENSURE(strstr(err.message, "twice.h5") &&
         strstr(err.message, "two columns with one name"));
  ENSURE(access(path, F_OK) != 0 && temporaries() == 0);
  // Not committed: discarded.
  path_in_dir(path, sizeof path, "dropped.h5");
  w = sc_h5_create(path, "output", kCols, kNames, NULL, &err);
  ENSURE(w != NULL);
  double v[kCols] = {0};
  ENSURE(sc_h5_row(w, v, &err));
  sc_h5_destroy(w);
  ENSURE(access(path, F_OK) != 0 && temporaries() == 0);
  // A folder that is not there: the option's name.
  memset(&err, 0, sizeof err);
  ENSURE(!sc_h5_create("/nonexistent-sidcar/x.h5", "output", kCols, kNames,
                       NULL, &err));
  ENSURE(strstr(err.message, "option --output") &&
         strstr(err.message, "/nonexistent-sidcar/x.h5"));
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  snprintf(g_dir, sizeof g_dir, "/tmp/sidcar-h5-test-XXXXXX");
  if (!mkdtemp(g_dir)) {
    perror("mkdtemp");
    return 2;
  }
  RUN_TEST(test_values_bit_exact, filter);
  RUN_TEST(test_byte_identical, filter);
  RUN_TEST(test_no_rows, filter);
  RUN_TEST(test_failures_leave_nothing, filter);
  const char *names[] = {"exact.h5", "a.h5", "b.h5", "empty.h5"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
    char p[128];
    path_in_dir(p, sizeof p, names[i]);
    unlink(p);
  }
  rmdir(g_dir);
  TEST_MAIN_END();
}
