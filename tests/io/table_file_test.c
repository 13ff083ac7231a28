// The numeric table reader: separators, header, comments, CRLF, blank
// lines, and errors that name the real 1-based file line.
#include "sidcar/table_file.h"
#include "test.h"

#include <unistd.h>

static const char *const kNames2[] = {"t", "x"};
static const char *const kNames3[] = {"t", "x", "v"};

// The temporary file of the last read_text (already removed again).
static char g_path[64];

// Writes `len` bytes of `text` to a fresh file under /tmp, reads it with
// sc_table_read, removes the file. g_path keeps the name for messages.
static bool read_bytes(const char *text, size_t len, size_t cols,
                       bool increasing_first, size_t min_rows, scTable *t,
                       scError *err) {
  snprintf(g_path, sizeof g_path, "/tmp/sidcar-table-test-XXXXXX");
  int fd = mkstemp(g_path);
  if (fd < 0) {
    perror("mkstemp");
    exit(2);
  }
  if (write(fd, text, len) != (ssize_t)len) {
    perror("write");
    exit(2);
  }
  close(fd);
  memset(err, 0, sizeof *err);
  bool ok = sc_table_read(g_path, cols, cols == 3 ? kNames3 : kNames2,
                          increasing_first, min_rows, t, err);
  unlink(g_path);
  return ok;
}

static bool read_text(const char *text, size_t cols, bool increasing_first,
                      size_t min_rows, scTable *t, scError *err) {
  return read_bytes(text, strlen(text), cols, increasing_first, min_rows, t,
                    err);
}

// True when the message starts with "<g_path>:<line>: ".
static bool names_line(const scError *err, size_t line) {
  char want[96];
  snprintf(want, sizeof want, "%s:%zu: ", g_path, line);
  if (strncmp(err->message, want, strlen(want)) != 0) {
    fprintf(stderr, "  message '%s' does not start with '%s'\n",
            err->message, want);
    return false;
  }
  return true;
}

static bool has(const scError *err, const char *fragment) {
  if (!strstr(err->message, fragment)) {
    fprintf(stderr, "  message '%s' lacks '%s'\n", err->message, fragment);
    return false;
  }
  return true;
}

// A failed read leaves nothing allocated.
static bool released(const scTable *t) {
  return t->value == NULL && t->line == NULL && t->rows == 0;
}

#define AT(t, r, c) ((t).value[(r) * (t).cols + (c)])

static void test_comma_separated(void) {
  scTable t;
  scError err;
  ENSURE(read_text("0,1.5\n0.25,-2e-3\n1,3\n", 2, true, 2, &t, &err));
  ENSURE(t.rows == 3 && t.cols == 2);
  ENSURE(AT(t, 0, 0) == 0.0 && AT(t, 0, 1) == 1.5);
  ENSURE(AT(t, 1, 0) == 0.25 && AT(t, 1, 1) == -2e-3);
  ENSURE(AT(t, 2, 0) == 1.0 && AT(t, 2, 1) == 3.0);
  ENSURE(t.line[0] == 1 && t.line[1] == 2 && t.line[2] == 3);
  double col[3];
  sc_table_column(&t, 1, col);
  ENSURE(col[0] == 1.5 && col[1] == -2e-3 && col[2] == 3.0);
  sc_table_free(&t);
  ENSURE(released(&t));
}

static void test_whitespace_separated(void) {
  scTable t;
  scError err;
  ENSURE(read_text("0 1\n1\t2\n  2   3  \n\t3 \t 4\t\n", 2, true, 2, &t,
                   &err));
  ENSURE(t.rows == 4);
  for (size_t r = 0; r < 4; ++r) {
    ENSURE(AT(t, r, 0) == (double)r);
    ENSURE(AT(t, r, 1) == (double)r + 1.0);
  }
  sc_table_free(&t);
}

static void test_mixed_separators(void) {
  scTable t;
  scError err;
  ENSURE(read_text("0, 1\n1 ,2\n2 , 3\n3\t,\t4\n4 5\n", 2, true, 2, &t,
                   &err));
  ENSURE(t.rows == 5);
  for (size_t r = 0; r < 5; ++r) {
    ENSURE(AT(t, r, 0) == (double)r);
    ENSURE(AT(t, r, 1) == (double)r + 1.0);
  }
  sc_table_free(&t);
  // commas and spaces in one row
  ENSURE(read_text("0, 1 2\n1 2,3\n", 3, true, 1, &t, &err));
  ENSURE(t.rows == 2 && AT(t, 0, 2) == 2.0 && AT(t, 1, 1) == 2.0);
  sc_table_free(&t);
}

static void test_header_only_first_nonblank_line(void) {
  scTable t;
  scError err;
  ENSURE(read_text("t,x\n0,1\n1,2\n", 2, true, 2, &t, &err));
  ENSURE(t.rows == 2 && t.line[0] == 2 && t.line[1] == 3);
  sc_table_free(&t);
  // blank and comment lines before the header are fine
  ENSURE(read_text("\n# made by hand\n\n  t [s]   x [m]\n0 1\n1 2\n", 2,
                   true, 2, &t, &err));
  ENSURE(t.rows == 2 && t.line[0] == 5 && AT(t, 0, 1) == 1.0);
  sc_table_free(&t);
  // a header with a different number of fields than the data is a header
  ENSURE(read_text("time displacement of the piston\n0 1\n1 2\n", 2, true, 2,
                   &t, &err));
  ENSURE(t.rows == 2);
  sc_table_free(&t);
  // a non-numeric line after the first data line is an error on its line
  ENSURE(!read_text("0,1\n\nt,x\n2,3\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "'t'") && has(&err, "not a number"));
  ENSURE(released(&t));
  // a second header line is an error too
  ENSURE(!read_text("t,x\n# units\nt[s],x[m]\n0,1\n1,2\n", 2, true, 2, &t,
                    &err));
  ENSURE(names_line(&err, 3));
  ENSURE(released(&t));
  // a bad field in the middle of a data row names its column
  ENSURE(!read_text("t,x\n0,1\n1,1.2.3\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "x: '1.2.3' is not a number"));
}

static void test_comments(void) {
  scTable t;
  scError err;
  ENSURE(read_text("# full-line comment\n0,1 # trailing\n1,2#no space\n"
                   "   # indented comment\n2 3 #, 4, 5\n#\n",
                   2, true, 2, &t, &err));
  ENSURE(t.rows == 3);
  ENSURE(t.line[0] == 2 && t.line[1] == 3 && t.line[2] == 5);
  ENSURE(AT(t, 1, 1) == 2.0 && AT(t, 2, 1) == 3.0);
  sc_table_free(&t);
  // a header may carry a comment as well
  ENSURE(read_text("t,x # seconds, metres\n0,1\n1,2\n", 2, true, 2, &t,
                   &err));
  ENSURE(t.rows == 2);
  sc_table_free(&t);
}

static void test_crlf(void) {
  scTable t;
  scError err;
  ENSURE(read_text("t, x\r\n0, 1\r\n\r\n1, 2\r\n2 3 # c\r\n", 2, true, 2, &t,
                   &err));
  ENSURE(t.rows == 3);
  ENSURE(t.line[0] == 2 && t.line[1] == 4 && t.line[2] == 5);
  ENSURE(AT(t, 1, 1) == 2.0 && AT(t, 2, 1) == 3.0);
  sc_table_free(&t);
  // errors in a CRLF file: the real line, and no CR in the message
  ENSURE(!read_text("0,1\r\n\r\n1,abc\r\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "'abc'"));
  ENSURE(strchr(err.message, '\r') == NULL);
  ENSURE(!read_text("0,1\r\n1,2,3\r\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 2));
  ENSURE(strchr(err.message, '\r') == NULL);
}

static void test_blank_lines_and_no_final_newline(void) {
  scTable t;
  scError err;
  ENSURE(read_text("\n\n0,1\n   \n\t\n1,2\n\n\n", 2, true, 2, &t, &err));
  ENSURE(t.rows == 2 && t.line[0] == 3 && t.line[1] == 6);
  sc_table_free(&t);
  ENSURE(read_text("0,1\n1,2", 2, true, 2, &t, &err));
  ENSURE(t.rows == 2 && AT(t, 1, 1) == 2.0 && t.line[1] == 2);
  sc_table_free(&t);
}

static void test_error_lines_are_file_lines(void) {
  scTable t;
  scError err;
  // line 7 goes back in time against line 6
  ENSURE(!read_text("# a\nt x\n\n0,1\n\n1,2 # b\n0.5,3\n", 2, true, 2, &t,
                    &err));
  ENSURE(names_line(&err, 7));
  ENSURE(has(&err, "line 6"));
  ENSURE(released(&t));
  // a long comment line counts as one line
  char big[20000];
  size_t n = 0;
  big[n++] = '#';
  while (n < 15000) big[n++] = 'c';
  n += (size_t)snprintf(big + n, sizeof big - n, "\n0 1\n1 2\n2 x\n");
  ENSURE(!read_bytes(big, n, 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 4));
  // a NUL byte is reported on its line
  static const char nul[] = "0,1\n1,2\n2\0,3\n";
  ENSURE(!read_bytes(nul, sizeof nul - 1, 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "NUL"));
}

static void test_min_rows(void) {
  scTable t;
  scError err;
  ENSURE(!read_text("0,1\n", 2, true, 2, &t, &err));
  ENSURE(has(&err, g_path) && has(&err, "at least 2") && has(&err, "found 1"));
  ENSURE(released(&t));
  ENSURE(read_text("0,1\n", 2, true, 1, &t, &err));
  ENSURE(t.rows == 1);
  sc_table_free(&t);
  // empty, blank-only, header-and-comments-only files have no data rows
  const char *const empty[] = {"", "\n\n  \n", "t,x\n# nothing\n\n",
                               "# only\n# comments\n"};
  for (size_t i = 0; i < sizeof empty / sizeof empty[0]; ++i) {
    ENSURE(!read_text(empty[i], 2, true, 1, &t, &err));
    ENSURE(has(&err, g_path) && has(&err, "no data rows"));
    ENSURE(released(&t));
  }
  // with min_rows 0 an empty table is fine
  ENSURE(read_text("t,x\n", 2, true, 0, &t, &err));
  ENSURE(t.rows == 0);
  sc_table_free(&t);
  // many rows (more than the first allocation)
  enum { N = 5000 };
  static char many[N * 24];
  size_t n = 0;
  for (int i = 0; i < N; ++i)
    n += (size_t)snprintf(many + n, sizeof many - n, "%d,%d\n", i, -i);
  ENSURE(read_bytes(many, n, 2, true, N, &t, &err));
  ENSURE(t.rows == N && AT(t, N - 1, 1) == -(N - 1) && t.line[N - 1] == N);
  sc_table_free(&t);
}

static void test_increasing_first(void) {
  scTable t;
  scError err;
  ENSURE(!read_text("0,1\n1,2\n1,3\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "line 2") && has(&err, "increasing t"));
  ENSURE(!read_text("0,1\n2,2\n1,3\n", 2, true, 2, &t, &err));
  ENSURE(names_line(&err, 3));
  // without the check, any order is fine
  ENSURE(read_text("0,1\n2,2\n1,3\n1,4\n", 2, false, 2, &t, &err));
  ENSURE(t.rows == 4 && AT(t, 2, 0) == 1.0);
  sc_table_free(&t);
}

static void test_nan_and_inf_rejected(void) {
  scTable t;
  scError err;
  const char *const bad[] = {"0,1\n1,nan\n",  "0,1\n1,NaN\n",
                             "0,1\n1,inf\n",  "0,1\n1,-Infinity\n",
                             "0,1\ninf,2\n",  "0,1\n1,1e999\n"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    ENSURE(!read_text(bad[i], 2, false, 1, &t, &err));
    ENSURE(names_line(&err, 2));
    ENSURE(has(&err, "finite"));
    ENSURE(released(&t));
  }
  // in the first row it is not mistaken for a header
  ENSURE(!read_text("nan,1\n1,2\n", 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 1));
  ENSURE(has(&err, "t:") && has(&err, "finite"));
  ENSURE(!read_text("t,x\n0,inf\n", 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 2));
  ENSURE(has(&err, "x:"));
}

static void test_empty_field(void) {
  scTable t;
  scError err;
  const char *const bad[] = {"1,,2\n", "1, ,2\n", ",1,2\n", "1,2,\n",
                             "1,2, \r\n", "1 2 ,\n"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    ENSURE(!read_text(bad[i], 3, false, 1, &t, &err));
    ENSURE(names_line(&err, 1));
    ENSURE(has(&err, "empty field"));
    ENSURE(released(&t));
  }
  ENSURE(!read_text("0,1,2\n\n1,,2\n", 3, false, 1, &t, &err));
  ENSURE(names_line(&err, 3));
  ENSURE(has(&err, "empty field"));
}

static void test_column_count_names_columns(void) {
  scTable t;
  scError err;
  ENSURE(!read_text("0,1,2\n1,2\n", 3, false, 1, &t, &err));
  ENSURE(names_line(&err, 2));
  ENSURE(has(&err, "expected 3 columns (t, x, v)") && has(&err, "found 2"));
  ENSURE(released(&t));
  ENSURE(!read_text("t x\n0 1 2 3\n", 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 2));
  ENSURE(has(&err, "expected 2 columns (t, x)") && has(&err, "found 4"));
  ENSURE(!read_text("5\n", 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 1));
  ENSURE(has(&err, "found 1"));
  // more fields than the reader ever keeps
  ENSURE(!read_text("0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19\n", 2,
                    false, 1, &t, &err));
  ENSURE(names_line(&err, 1));
  ENSURE(has(&err, "expected 2 columns"));
}

// A spreadsheet's ';' export and an editor's byte-order mark are named,
// not reported as a header or a bad number.
static void test_semicolon_and_bom(void) {
  scTable t;
  scError err;
  const char *const semi[] = {"t;x\n0;1\n1;2\n", "0;1\n", "0,5;1,5\n",
                              "# t;x in a comment is fine\n0 1\n1;2\n"};
  const size_t semi_line[] = {1, 1, 1, 3};
  for (size_t i = 0; i < sizeof semi / sizeof semi[0]; ++i) {
    ENSURE(!read_text(semi[i], 2, false, 1, &t, &err));
    ENSURE(names_line(&err, semi_line[i]));
    ENSURE(has(&err, "';' is not a column separator: use commas or spaces"));
    ENSURE(released(&t));
  }
  const char bom[] = "\xEF\xBB\xBFt,x\n0,1\n1,2\n";
  ENSURE(!read_text(bom, 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 1));
  ENSURE(has(&err, "UTF-8 byte-order mark: save the file without it"));
  ENSURE(released(&t));
  // a BOM's bytes further on are just a bad field
  ENSURE(!read_text("0,1\n\xEF\xBB\xBF" "1,2\n", 2, false, 1, &t, &err));
  ENSURE(names_line(&err, 2));
  ENSURE(has(&err, "not a number"));
  // a comment with ';' after the data is cut before the check
  ENSURE(read_text("0,1 # a;b\n1,2\n", 2, false, 1, &t, &err));
  ENSURE(t.rows == 2);
  sc_table_free(&t);
}

static void test_missing_file(void) {
  scTable t;
  scError err = {{0}};
  const char *path = "/tmp/sidcar-table-test-does-not-exist/none.csv";
  ENSURE(!sc_table_read(path, 2, kNames2, true, 2, &t, &err));
  ENSURE(strncmp(err.message, path, strlen(path)) == 0);
  ENSURE(strstr(err.message, "cannot open"));
  ENSURE(released(&t));
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : NULL;
  RUN_TEST(test_comma_separated, filter);
  RUN_TEST(test_whitespace_separated, filter);
  RUN_TEST(test_mixed_separators, filter);
  RUN_TEST(test_header_only_first_nonblank_line, filter);
  RUN_TEST(test_comments, filter);
  RUN_TEST(test_crlf, filter);
  RUN_TEST(test_blank_lines_and_no_final_newline, filter);
  RUN_TEST(test_error_lines_are_file_lines, filter);
  RUN_TEST(test_min_rows, filter);
  RUN_TEST(test_increasing_first, filter);
  RUN_TEST(test_nan_and_inf_rejected, filter);
  RUN_TEST(test_empty_field, filter);
  RUN_TEST(test_semicolon_and_bom, filter);
  RUN_TEST(test_column_count_names_columns, filter);
  RUN_TEST(test_missing_file, filter);
  TEST_MAIN_END();
}
