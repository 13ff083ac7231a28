// Columns of doubles as an HDF5 file (see hdf5_writer.h).
#include "sidcar/hdf5_writer.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sidcar/output_file.h"

// Rows are copied whole (sequential stores) and moved into the columns
// 32 at a time: four cache lines a column, so that a row does not touch a
// page a column (the column buffers are 8 KiB apart: 932 pages a row for
// the car). 32 rather than 8: 6 % less CPU a row in the writer alone.
enum { kStageRows = 32 };

struct scH5Writer {
  scOutputFile out; // the temporary name and the rename (output_file.h)
  hid_t file;
  int ncol;
  hid_t *dset;      // one dataset a column
  hid_t text, scalar; // while creating: the attributes' type and space
  hid_t group;      // while creating: the last column's group, open
  char group_name[512];
  double *buf;      // SC_H5_BUFFER_ROWS rows a column, column after column
                    // (each column's whole chunks, as H5Dwrite_chunk takes)
  int nbuf;         // rows buffered
  double *stage;    // kStageRows rows, row after row (sc_h5_row's copy)
  int nstage;       // rows staged
  hsize_t rows;     // rows in the file
  hsize_t planned;  // the datasets' fixed length (0: grown as rows come)
  int chunk_rows;   // SC_H5_CHUNK_ROWS, or `planned` when that is fewer
  bool ended;       // sc_h5_end_rows done: the datasets written and closed
};

// sidcar reports HDF5's failures in its own words: no error stacks. The
// setting is the calling thread's (HDF5's thread-safe build keeps one a
// thread): set by each call that may be a thread's first (the recorder
// makes the file on its writer thread and closes it on the caller's).
static void quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

static bool h5_failed(scH5Writer *w, const char *call, scError *err) {
  sc_error_set(err, "cannot write '%s': HDF5's %s failed", w->out.path, call);
  return false;
}

static bool attr_failed(scH5Writer *w, const char *key, scError *err) {
  sc_error_set(err, "cannot write '%s': HDF5 cannot write the attribute "
               "'%s'", w->out.path, key);
  return false;
}

// `n` bytes of `name` as an HDF5 link name: '%' and '/' as %25 and %2F, so
// every name maps back to the one it came from.
static void link_name(const char *name, size_t n, char *out, size_t size) {
  size_t k = 0;
  for (size_t i = 0; i < n && k + 4 < size; ++i) {
    if (name[i] == '%' || name[i] == '/') k += (size_t)snprintf(
        out + k, size - k, "%%%02X", (unsigned char)name[i]);
    else out[k++] = name[i];
  }
  out[k] = 0;
  // "." is the group itself in an HDF5 path.
  if (strcmp(out, ".") == 0) snprintf(out, size, "%%2E");
}

// Splits "element.quantity[unit]" into its group (the element, "" for a
// column of the root), dataset name and unit, at the last '.' before the
// brackets (a link's name may hold dots, a quantity's does not).
static void split_column(const char *name, char *group, char *dataset,
                         char *unit, size_t size) {
  const char *bracket = strrchr(name, '[');
  size_t len = strlen(name);
  size_t stem = len;
  unit[0] = 0;
  if (bracket && len > 0 && name[len - 1] == ']') {
    stem = (size_t)(bracket - name);
    snprintf(unit, size, "%.*s", (int)(len - stem - 2), bracket + 1);
  }
  const char *dot = NULL;
  for (const char *p = name; p < name + stem; ++p)
    if (*p == '.') dot = p;
  if (!dot) {
    group[0] = 0;
    link_name(name, stem, dataset, size);
    if (strcmp(dataset, "t") == 0) snprintf(dataset, size, "time");
    return;
  }
  link_name(name, (size_t)(dot - name), group, size);
  // The root's `time` is the time: an element of that name is written
  // %74ime ('t' escaped).
  if (strcmp(group, "time") == 0) snprintf(group, size, "%%74ime");
  link_name(dot + 1, (size_t)(name + stem - dot - 1), dataset, size);
}

// Where column col's attributes go (-1: the root group).
static hid_t owner(const scH5Writer *w, int col) {
  return col < 0 ? w->file : w->dset[col];
}

static bool write_attr(scH5Writer *w, int col, const char *key, hid_t type,
                       hid_t space, const void *data, scError *err) {
  quiet();
  hid_t a = H5Acreate2(owner(w, col), key, type, space, H5P_DEFAULT,
                       H5P_DEFAULT);
  // (no data: an empty array, nothing to write)
  bool ok = a >= 0 && (!data || H5Awrite(a, type, data) >= 0);
  if (a >= 0) ok = H5Aclose(a) >= 0 && ok;
  return ok || attr_failed(w, key, err);
}

static hid_t text_type(void) {
  quiet();
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t >= 0 && (H5Tset_size(t, H5T_VARIABLE) < 0 ||
                 H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
    H5Tclose(t);
    return -1;
  }
  return t;
}

bool sc_h5_attr_texts(scH5Writer *w, int col, const char *key, int n,
                      char *const *values, scError *err) {
  hsize_t dims[1] = {(hsize_t)n};
  hid_t t = text_type();
  hid_t s = H5Screate_simple(1, dims, NULL);
  bool ok = t >= 0 && s >= 0 &&
            write_attr(w, col, key, t, s, n > 0 ? values : NULL, err);
  if (t < 0 || s < 0) h5_failed(w, "H5Tcopy", err);
  if (s >= 0) H5Sclose(s);
  if (t >= 0) H5Tclose(t);
  return ok;
}

bool sc_h5_attr_text(scH5Writer *w, int col, const char *key,
                     const char *value, scError *err) {
  if (!value) value = "";
  if (w->text >= 0) // (made once for the datasets' three each)
    return write_attr(w, col, key, w->text, w->scalar, &value, err);
  hid_t t = text_type();
  hid_t s = H5Screate(H5S_SCALAR);
  bool ok = t >= 0 && s >= 0 && write_attr(w, col, key, t, s, &value, err);
  if (t < 0 || s < 0) h5_failed(w, "H5Tcopy", err);
  if (s >= 0) H5Sclose(s);
  if (t >= 0) H5Tclose(t);
  return ok;
}

static bool scalar_attr(scH5Writer *w, int col, const char *key,
                        hid_t file_type, hid_t mem_type, const void *v,
                        scError *err) {
  quiet();
  hid_t s = H5Screate(H5S_SCALAR);
  if (s < 0) return h5_failed(w, "H5Screate", err);
  hid_t a = H5Acreate2(owner(w, col), key, file_type, s, H5P_DEFAULT,
                       H5P_DEFAULT);
  bool ok = a >= 0 && H5Awrite(a, mem_type, v) >= 0;
  if (a >= 0) ok = H5Aclose(a) >= 0 && ok;
  H5Sclose(s);
  return ok || attr_failed(w, key, err);
}

bool sc_h5_attr_double(scH5Writer *w, int col, const char *key, double value,
                       scError *err) {
  return scalar_attr(w, col, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value,
                     err);
}

bool sc_h5_attr_doubles(scH5Writer *w, int col, const char *key, int n,
                        const double *values, scError *err) {
  quiet();
  hsize_t dims[1] = {(hsize_t)n};
  hid_t s = H5Screate_simple(1, dims, NULL);
  if (s < 0) return h5_failed(w, "H5Screate", err);
  hid_t a = H5Acreate2(owner(w, col), key, H5T_IEEE_F64LE, s, H5P_DEFAULT,
                       H5P_DEFAULT);
  bool ok = a >= 0 &&
            (n == 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, values) >= 0);
  if (a >= 0) ok = H5Aclose(a) >= 0 && ok;
  H5Sclose(s);
  return ok || attr_failed(w, key, err);
}

bool sc_h5_attr_long(scH5Writer *w, int col, const char *key, long value,
                     scError *err) {
  long long v = value;
  return scalar_attr(w, col, key, H5T_STD_I64LE, H5T_NATIVE_LLONG, &v, err);
}

// The group `name` of the file (created the first time; "" the root),
// kept open in w->group while the next columns are in it too (an
// element's columns mostly come together).
static hid_t open_group(scH5Writer *w, const char *name, hid_t gcpl) {
  if (w->group >= 0 && strcmp(w->group_name, name) == 0) return w->group;
  if (w->group >= 0) H5Gclose(w->group);
  w->group = -1;
  hid_t g;
  if (!*name) {
    g = H5Gopen2(w->file, "/", H5P_DEFAULT);
  } else {
    htri_t exists = H5Lexists(w->file, name, H5P_DEFAULT);
    g = exists < 0 ? -1
        : exists   ? H5Gopen2(w->file, name, H5P_DEFAULT)
                   : H5Gcreate2(w->file, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  }
  if (g >= 0) {
    w->group = g;
    snprintf(w->group_name, sizeof w->group_name, "%s", name);
  }
  return g;
}

// Column c's dataset with its units, description and column name.
static bool make_dataset(scH5Writer *w, int c, const char *name,
                         const char *description, hid_t gcpl, hid_t dcpl,
                         scError *err) {
  char group[512], dataset[512], unit[512];
  split_column(name, group, dataset, unit, sizeof group);
  hid_t g = open_group(w, group, gcpl);
  if (g < 0) {
    sc_error_set(err, "cannot write '%s': cannot make the group '%s' of "
                 "column '%s'", w->out.path, group, name);
    return false;
  }
  // Planned: made at their length, fixed (HDF5's fixed-array chunk index,
  // no extent to change a flush); else empty and extendible.
  hsize_t dims[1] = {w->planned};
  hsize_t maxdims[1] = {w->planned ? w->planned : H5S_UNLIMITED};
  hid_t space = H5Screate_simple(1, dims, maxdims);
  w->dset[c] = space < 0 ? -1 : H5Dcreate2(g, dataset, H5T_IEEE_F64LE, space,
                                           H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (space >= 0) H5Sclose(space);
  if (w->dset[c] < 0) {
    sc_error_set(err, "cannot write '%s': cannot make the dataset '%s/%s' of "
                 "column '%s' (two columns with one name?)", w->out.path,
                 group, dataset, name);
    return false;
  }
  return sc_h5_attr_text(w, c, "units", unit, err) &&
         (!description ||
          sc_h5_attr_text(w, c, "description", description, err)) &&
         sc_h5_attr_text(w, c, "column", name, err);
}

// The handles kept while the datasets are made, closed.
static void end_creation(scH5Writer *w) {
  if (w->group >= 0) H5Gclose(w->group);
  if (w->text >= 0) H5Tclose(w->text);
  if (w->scalar >= 0) H5Sclose(w->scalar);
  w->group = w->text = w->scalar = -1;
}

scH5Writer *sc_h5_create(const char *path, const char *option, int ncol,
                         const char *const *names,
                         const char *const *descriptions, scError *err) {
  return sc_h5_create_planned(path, option, ncol, names, descriptions, 0,
                              err);
}

scH5Writer *sc_h5_create_planned(const char *path, const char *option,
                                 int ncol, const char *const *names,
                                 const char *const *descriptions,
                                 long rows, scError *err) {
  // No close of what is still open at the process's exit: a file whose
  // close failed (a full disk) stays open in HDF5, which would try again
  // and crash in its exit handler (SIGSEGV in H5F__close_cb, HDF5 1.10.8);
  // its temporary file is removed anyway. Effective only as the process's
  // first HDF5 call (its exit handler is registered by the first).
  H5dont_atexit();
  quiet();
  scH5Writer *w = calloc(1, sizeof *w);
  if (w) {
    w->file = w->text = w->scalar = w->group = -1;
    w->ncol = ncol;
    w->planned = rows > 0 && rows <= SC_H5_MAX_PLANNED_ROWS ? (hsize_t)rows
                                                            : 0;
    // (a chunk is at most a fixed length long: HDF5's rule)
    w->chunk_rows = w->planned && w->planned < SC_H5_CHUNK_ROWS
                        ? (int)w->planned : SC_H5_CHUNK_ROWS;
    w->dset = malloc((size_t)ncol * sizeof *w->dset);
    w->buf = malloc((size_t)ncol * SC_H5_BUFFER_ROWS * sizeof *w->buf);
    w->stage = malloc((size_t)ncol * kStageRows * sizeof *w->stage);
  }
  if (!w || !w->dset || !w->buf || !w->stage) {
    sc_error_set(err, "out of memory");
    sc_h5_destroy(w);
    return NULL;
  }
  for (int c = 0; c < ncol; ++c) w->dset[c] = -1;
  // The temporary name (mkstemp, beside the target), made anew by HDF5
  // under that name: removed first and created exclusively (O_EXCL), not
  // truncated (O_TRUNC): ext4 writes back a file truncated to 0 when it is
  // closed (its auto_da_alloc), which made the file's close 0.01-0.06 s of
  // the finish, the data written back while the caller waited. (A name
  // taken in between, by another mkstemp drawing the same six characters
  // in that instant, makes the create fail, never a file shared.)
  if (!sc_output_open(&w->out, path, option, err)) {
    sc_h5_destroy(w);
    return NULL;
  }
  fclose(w->out.fp);
  w->out.fp = NULL;
  unlink(w->out.tmp_path);
  // No time stamps in object headers (byte-identical files), the file and
  // every object closed together, no chunk cache: whole chunks go to the
  // file as they are written (else HDF5 keeps up to 1 MB a dataset, the
  // whole car's run, until the close). The cache is turned off for the
  // file, not in a dataset access list: each dataset keeps a copy of its
  // own list, and the car's 932 closed in 0.0035-0.004 s against
  // 0.0055-0.008 s. The file format of HDF5 1.10 (read by 1.10 and later):
  // its chunk indexes, an extensible array for an extendible dimension (not
  // a B-tree), a fixed array for a planned one. Measured (948 columns):
  // 1.2x faster than HDF5's default (1.8) format. (Paged file space would
  // save as much again, but its superblock extension has time stamps HDF5
  // 1.10.8 does not let one turn off: files would not be byte-identical.)
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  hsize_t chunk[1] = {(hsize_t)w->chunk_rows};
  bool ok = fcpl >= 0 && fapl >= 0 && gcpl >= 0 && dcpl >= 0 &&
            H5Pset_obj_track_times(fcpl, 0) >= 0 &&
            H5Pset_obj_track_times(gcpl, 0) >= 0 &&
            H5Pset_obj_track_times(dcpl, 0) >= 0 &&
            H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) >= 0 &&
            H5Pset_chunk(dcpl, 1, chunk) >= 0 &&
            H5Pset_cache(fapl, 0, 0, 0, 1.0) >= 0 &&
            H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) >=
                0;
  if (!ok) h5_failed(w, "H5Pcreate", err);
  if (ok && (w->file = H5Fcreate(w->out.tmp_path, H5F_ACC_EXCL, fcpl,
                                 fapl)) < 0)
    ok = h5_failed(w, "H5Fcreate", err);
  if (ok && ((w->text = text_type()) < 0 ||
             (w->scalar = H5Screate(H5S_SCALAR)) < 0))
    ok = h5_failed(w, "H5Tcopy", err);
  for (int c = 0; ok && c < ncol; ++c)
    ok = make_dataset(w, c, names[c], descriptions ? descriptions[c] : NULL,
                      gcpl, dcpl, err);
  end_creation(w);
  // The datasets' headers and attributes to the file now (on the
  // recorder's writer thread, while the run steps): with planned lengths
  // they do not change again, and the close has less to write (the car's
  // 932 datasets: the file's close 0.007 against 0.011 s).
  if (ok && H5Fflush(w->file, H5F_SCOPE_LOCAL) < 0)
    ok = h5_failed(w, "H5Fflush", err);
  H5Pclose(fcpl);
  H5Pclose(fapl);
  H5Pclose(gcpl);
  H5Pclose(dcpl);
  if (!ok) {
    sc_h5_destroy(w);
    return NULL;
  }
  return w;
}

// The staged rows into the columns' buffers.
static void unstage(scH5Writer *w) {
  for (int c = 0; c < w->ncol; ++c) {
    double *to = w->buf + (size_t)c * SC_H5_BUFFER_ROWS + (size_t)w->nbuf;
    for (int k = 0; k < w->nstage; ++k)
      to[k] = w->stage[(size_t)k * (size_t)w->ncol + (size_t)c];
  }
  w->nbuf += w->nstage;
  w->nstage = 0;
}

// The buffered rows to the file: each column's dataset longer by them,
// its whole chunks written as they are (H5Dwrite_chunk: no selection, no
// conversion; the chunks are stored raw, no filter). A last chunk partly
// filled is padded with the fill value, 0, as H5Dwrite would store it.
static bool flush_rows(scH5Writer *w, scError *err) {
  unstage(w);
  if (w->nbuf == 0) return true;
  const int n = w->chunk_rows; // (the buffer's rows, or all the planned)
  int nchunk = (w->nbuf + n - 1) / n;
  size_t pad = (size_t)nchunk * (size_t)n - (size_t)w->nbuf;
  hsize_t size[1] = {w->rows + (hsize_t)w->nbuf};
  bool ok = true;
  for (int c = 0; ok && c < w->ncol; ++c) {
    double *col = w->buf + (size_t)c * SC_H5_BUFFER_ROWS;
    if (pad) memset(col + w->nbuf, 0, pad * sizeof *col);
    // (a planned dataset has its length already)
    ok = w->planned || H5Dset_extent(w->dset[c], size) >= 0;
    for (int k = 0; ok && k < nchunk; ++k) {
      hsize_t offset[1] = {w->rows + (hsize_t)k * (hsize_t)n};
      ok = H5Dwrite_chunk(w->dset[c], H5P_DEFAULT, 0, offset,
                          (size_t)n * sizeof *col,
                          col + (size_t)k * (size_t)n) >= 0;
    }
  }
  if (!ok) return h5_failed(w, "H5Dwrite_chunk", err);
  w->rows += (hsize_t)w->nbuf;
  w->nbuf = 0;
  return true;
}

bool sc_h5_row(scH5Writer *w, const double *values, scError *err) {
  if (w->ended) {
    sc_error_set(err, "cannot write '%s': a row after the last",
                 w->out.path);
    return false;
  }
  if (w->planned &&
      w->rows + (hsize_t)w->nbuf + (hsize_t)w->nstage == w->planned) {
    sc_error_set(err, "cannot write '%s': more rows than the %llu planned",
                 w->out.path, (unsigned long long)w->planned);
    return false;
  }
  memcpy(w->stage + (size_t)w->nstage * (size_t)w->ncol, values,
         (size_t)w->ncol * sizeof *values);
  if (++w->nstage < kStageRows) return true;
  unstage(w);
  if (w->nbuf < SC_H5_BUFFER_ROWS) return true;
  return flush_rows(w, err);
}

// Closes every dataset and the file (-1 afterwards); false if one fails.
static bool close_all(scH5Writer *w) {
  bool ok = true;
  for (int c = 0; w->dset && c < w->ncol; ++c) {
    if (w->dset[c] >= 0) ok = H5Dclose(w->dset[c]) >= 0 && ok;
    w->dset[c] = -1;
  }
  if (w->file >= 0) ok = H5Fclose(w->file) >= 0 && ok;
  w->file = -1;
  return ok;
}

// A planned file that got fewer rows (a run stopped early): its datasets
// cut to the rows written (the chunks past them were never written).
static bool cut_to_rows(scH5Writer *w, scError *err) {
  if (!w->planned || w->rows == w->planned) return true;
  hsize_t size[1] = {w->rows};
  bool ok = true;
  for (int c = 0; ok && c < w->ncol; ++c)
    ok = H5Dset_extent(w->dset[c], size) >= 0;
  return ok || h5_failed(w, "H5Dset_extent", err);
}

bool sc_h5_end_rows(scH5Writer *w, scError *err) {
  quiet();
  if (w->ended) return true;
  if (!flush_rows(w, err) || !cut_to_rows(w, err)) return false;
  bool ok = true;
  for (int c = 0; c < w->ncol; ++c) {
    if (w->dset[c] >= 0) ok = H5Dclose(w->dset[c]) >= 0 && ok;
    w->dset[c] = -1;
  }
  w->ended = true;
  return ok || h5_failed(w, "H5Dclose", err);
}

bool sc_h5_commit(scH5Writer *w, scError *err) {
  quiet();
  if (!sc_h5_end_rows(w, err)) return false;
  if (!close_all(w)) return h5_failed(w, "H5Fclose", err);
  return sc_output_commit(&w->out, err);
}

void sc_h5_destroy(scH5Writer *w) {
  if (!w) return;
  quiet();
  end_creation(w);
  close_all(w);
  sc_output_discard(&w->out);
  free(w->dset);
  free(w->buf);
  free(w->stage);
  free(w);
}
