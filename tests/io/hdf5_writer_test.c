// The HDF5 writer (src/io/hdf5_writer.c), read back through HDF5's own C
// API: every value bit for bit (the awkward doubles included: -0, the
// smallest subnormal, the largest double, NaN, infinities), across the
// buffer's flushes and a partial last chunk; the names' mapping to groups
// and datasets; units; attributes; byte-identical files; the all-or-nothing
// file (no temporary left, nothing where it failed); and planned files
// (sc_h5_create_planned): fixed-length datasets, cut to the rows written
// when fewer came, a row past the plan refused.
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

// `name` of g_dir made for `planned` rows (0: not planned) with `rows`
// rows and column 1's attribute `peak`; NULL on failure.
static scH5Writer *start_file(const char *name, long rows, long planned,
                              scError *err) {
  char path[128];
  path_in_dir(path, sizeof path, name);
  scH5Writer *w = sc_h5_create_planned(path, "output", kCols, kNames, kWhat,
                                       planned, err);
  bool ok = w != NULL;
  for (long r = 0; ok && r < rows; ++r) {
    double v[kCols];
    for (int c = 0; c < kCols; ++c) v[c] = value(r, c);
    ok = sc_h5_row(w, v, err);
  }
  if (ok && sc_h5_attr_double(w, 1, "peak", DBL_MAX, err)) return w;
  sc_h5_destroy(w);
  return NULL;
}

// The root's attributes, then w committed and destroyed.
static bool commit_file(scH5Writer *w, long rows, scError *err) {
  char *opts[] = {"--format", "hdf5"};
  const double peaks[3] = {-0.0, DBL_MAX, 1.0 / 3.0};
  bool ok = sc_h5_attr_text(w, -1, "status", "ok", err) &&
            sc_h5_attr_texts(w, -1, "options", 2, opts, err) &&
            sc_h5_attr_texts(w, -1, "none", 0, NULL, err) &&
            sc_h5_attr_double(w, -1, "dt_s", 1e-4, err) &&
            sc_h5_attr_long(w, -1, "rows", rows, err) &&
            sc_h5_attr_doubles(w, -1, "peaks", 3, peaks, err) &&
            sc_h5_commit(w, err);
  sc_h5_destroy(w);
  return ok;
}

// Writes `rows` rows and the attributes into `name` of g_dir, a file
// planned for `planned` rows (0: not planned).
static bool write_planned(const char *name, long rows, long planned,
                          scError *err) {
  scH5Writer *w = start_file(name, rows, planned, err);
  return w && commit_file(w, rows, err);
}

static bool write_file(const char *name, long rows, scError *err) {
  return write_planned(name, rows, 0, err);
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

// `name` of g_dir holds `rows` rows of value(), bit for bit, in every
// column, with its names, units and attributes.
static void check_file(const char *name, long rows) {
  char path[128];
  path_in_dir(path, sizeof path, name);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  ENSURE(f >= 0);
  double *v = malloc((size_t)rows * sizeof *v);
  int bad = 0;
  for (int c = 0; c < kCols; ++c) {
    hid_t d = H5Dopen2(f, kPaths[c], H5P_DEFAULT);
    ENSURE(d >= 0);
    hid_t s = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(s, &n, NULL);
    H5Sclose(s);
    ENSURE(n == (hsize_t)rows);
    // Stored as IEEE little-endian doubles, whatever the machine.
    hid_t type = H5Dget_type(d);
    ENSURE(H5Tequal(type, H5T_IEEE_F64LE) > 0);
    H5Tclose(type);
    ENSURE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >=
           0);
    for (long r = 0; r < rows; ++r)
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

// Two flushes of the buffer (SC_H5_BUFFER_ROWS rows each), then a partial
// last chunk of 52 rows at the commit.
static void test_values_bit_exact(void) {
  scError err = {{0}};
  enum { kRows = 2 * SC_H5_BUFFER_ROWS + 52 };
  ENSURE(write_file("exact.h5", kRows, &err));
  ENSURE(temporaries() == 0);
  check_file("exact.h5", kRows);
}

// Dataset `dset` of g_dir's `name`: its length, maximum length, chunk
// length and bytes stored (the chunks written).
typedef struct Shape {
  hsize_t n, max, chunk, stored;
} Shape;

static Shape shape_of(const char *name, const char *dset) {
  char path[128];
  path_in_dir(path, sizeof path, name);
  Shape sh = {0, 0, 0, 0};
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = f >= 0 ? H5Dopen2(f, dset, H5P_DEFAULT) : -1;
  if (d >= 0) {
    hid_t s = H5Dget_space(d);
    H5Sget_simple_extent_dims(s, &sh.n, &sh.max);
    H5Sclose(s);
    hid_t p = H5Dget_create_plist(d);
    H5Pget_chunk(p, 1, &sh.chunk);
    H5Pclose(p);
    sh.stored = H5Dget_storage_size(d);
    H5Dclose(d);
  }
  if (f >= 0) H5Fclose(f);
  return sh;
}

// Planned for as many rows as written: the same values as a file grown
// row by row (bit for bit), its datasets of fixed length (the plan).
static void test_planned_full(void) {
  scError err = {{0}};
  enum { kRows = 2 * SC_H5_BUFFER_ROWS + 52 };
  ENSURE(write_planned("planned.h5", kRows, kRows, &err));
  ENSURE(temporaries() == 0);
  check_file("planned.h5", kRows);
  Shape sh = shape_of("planned.h5", "/mount_engine/z_force");
  ENSURE(sh.n == kRows && sh.max == kRows && sh.chunk == SC_H5_CHUNK_ROWS);
  // Unplanned: extendible.
  ENSURE(write_file("grown.h5", kRows, &err));
  sh = shape_of("grown.h5", "/mount_engine/z_force");
  ENSURE(sh.n == kRows && sh.max == H5S_UNLIMITED);
}

// A run stopped early: planned for 3000 rows, 1100 written (a flush of
// the buffer, then 76 at the commit). Every dataset is the 1100 rows,
// bit for bit, and holds only the chunks written: two of SC_H5_CHUNK_ROWS
// doubles (HDF5 allocates a chunk when it is written; the 1024 rows past
// the second were never written). Its maximum stays the plan.
static void test_planned_cut(void) {
  scError err = {{0}};
  enum { kRows = SC_H5_BUFFER_ROWS + 76, kPlan = 3000 };
  ENSURE(write_planned("cut.h5", kRows, kPlan, &err));
  ENSURE(temporaries() == 0);
  check_file("cut.h5", kRows);
  for (int c = 0; c < kCols; ++c) {
    Shape sh = shape_of("cut.h5", kPaths[c]);
    ENSURE(sh.n == kRows && sh.max == kPlan);
    ENSURE(sh.stored == 2 * SC_H5_CHUNK_ROWS * sizeof(double));
  }
  // No row: empty datasets, no chunk.
  ENSURE(write_planned("cut0.h5", 0, kPlan, &err));
  Shape sh = shape_of("cut0.h5", "/time");
  ENSURE(sh.n == 0 && sh.max == kPlan && sh.stored == 0);
}

// A plan shorter than a chunk: one chunk of the plan's length (HDF5 wants
// a chunk no longer than a fixed length), the file no larger than its
// rows; a plan past SC_H5_MAX_PLANNED_ROWS is not made (extendible).
static void test_planned_short_and_long(void) {
  scError err = {{0}};
  ENSURE(write_planned("short.h5", 37, 37, &err));
  check_file("short.h5", 37);
  Shape sh = shape_of("short.h5", "/time");
  ENSURE(sh.n == 37 && sh.max == 37 && sh.chunk == 37 &&
         sh.stored == 37 * sizeof(double));
  ENSURE(write_planned("short_cut.h5", 5, 37, &err));
  check_file("short_cut.h5", 5);
  ENSURE(shape_of("short_cut.h5", "/time").n == 5);
  ENSURE(write_planned("long.h5", 40, SC_H5_MAX_PLANNED_ROWS + 1L, &err));
  check_file("long.h5", 40);
  sh = shape_of("long.h5", "/time");
  ENSURE(sh.n == 40 && sh.max == H5S_UNLIMITED &&
         sh.chunk == SC_H5_CHUNK_ROWS);
}

// The rows ended before the commit (the recorder's writer thread's way):
// the root's attributes still written, a row or a dataset's attribute
// refused; the file holds every value bit for bit and its attributes.
static void test_end_rows(void) {
  scError err = {{0}};
  scH5Writer *w = start_file("ended.h5", 1100, 1100, &err);
  ENSURE(w != NULL);
  ENSURE(sc_h5_end_rows(w, &err) && sc_h5_end_rows(w, &err));
  double v[kCols] = {0};
  ENSURE(!sc_h5_row(w, v, &err) &&
         strstr(err.message, "a row after the last"));
  ENSURE(!sc_h5_attr_double(w, 1, "late", 1.0, &err) &&
         strstr(err.message, "'late'"));
  ENSURE(commit_file(w, 1100, &err));
  ENSURE(temporaries() == 0);
  check_file("ended.h5", 1100);
  Shape sh = shape_of("ended.h5", "/time");
  ENSURE(sh.n == 1100 && sh.max == 1100);
}

// A row past the plan fails, naming the file and the plan; nothing is
// left (the writer is destroyed, not committed).
static void test_planned_overflow(void) {
  scError err = {{0}};
  char path[128];
  path_in_dir(path, sizeof path, "over.h5");
  scH5Writer *w = sc_h5_create_planned(path, "output", kCols, kNames, NULL,
                                       10, &err);
  ENSURE(w != NULL);
  double v[kCols] = {0};
  bool ok = true;
  for (int r = 0; ok && r < 10; ++r) ok = sc_h5_row(w, v, &err);
  ENSURE(ok);
  ENSURE(!sc_h5_row(w, v, &err));
  ENSURE(strstr(err.message, "over.h5") &&
         strstr(err.message, "more rows than the 10 planned"));
  sc_h5_destroy(w);
  ENSURE(access(path, F_OK) != 0 && temporaries() == 0);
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

// Files `x` and `y` of g_dir are byte for byte the same.
static bool same_files(const char *x, const char *y) {
  char pa[128], pb[128];
  path_in_dir(pa, sizeof pa, x);
  path_in_dir(pb, sizeof pb, y);
  char *a = NULL, *b = NULL;
  long na = 0, nb = 0;
  bool ok = read_file(pa, &a, &na) && read_file(pb, &b, &nb) && na == nb &&
            memcmp(a, b, (size_t)na) == 0;
  free(a);
  free(b);
  return ok;
}

// The same calls give the same bytes (no time stamps in the file).
static void test_byte_identical(void) {
  scError err = {{0}};
  // Grown, planned, and planned then cut.
  ENSURE(write_file("a.h5", 300, &err));
  ENSURE(write_planned("pa.h5", 1100, 1100, &err));
  ENSURE(write_planned("pc.h5", 1100, 3000, &err));
  sleep(1); // a time stamp, were there one, would differ
  ENSURE(write_file("b.h5", 300, &err));
  ENSURE(write_planned("pb.h5", 1100, 1100, &err));
  ENSURE(write_planned("pd.h5", 1100, 3000, &err));
  ENSURE(same_files("a.h5", "b.h5") && same_files("pa.h5", "pb.h5") &&
         same_files("pc.h5", "pd.h5"));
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
  RUN_TEST(test_planned_full, filter);
  RUN_TEST(test_planned_cut, filter);
  RUN_TEST(test_planned_short_and_long, filter);
  RUN_TEST(test_planned_overflow, filter);
  RUN_TEST(test_end_rows, filter);
  const char *names[] = {"exact.h5", "a.h5", "b.h5", "empty.h5",
                         "planned.h5", "grown.h5", "cut.h5", "cut0.h5",
                         "short.h5", "short_cut.h5", "long.h5", "pa.h5",
                         "pb.h5", "pc.h5", "pd.h5", "ended.h5"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
    char p[128];
    path_in_dir(p, sizeof p, names[i]);
    unlink(p);
  }
  rmdir(g_dir);
  TEST_MAIN_END();
}
