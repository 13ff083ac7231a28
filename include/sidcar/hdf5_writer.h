/// @file hdf5_writer.h
/// A table of named double columns as an HDF5 file (the C API of libhdf5),
/// written the way sidcar/output_file.h writes: under a temporary name
/// beside the target, renamed into place when complete, removed otherwise.
///
/// Layout, for a column "element.quantity[unit]": the group /element
/// holding the 1-D dataset `quantity` (exact IEEE doubles, little endian,
/// chunked, one value per row: extendible, or of a fixed maximum length
/// when the rows are planned, sc_h5_create_planned) with the attributes
/// `units` (the text in the brackets), `description` and `column` (the
/// whole name, as the CSV's header has it). A column without an element
/// ("t[s]") is a dataset of the root: "t[s]" becomes /time, the time shared
/// by all.
/// The element is what comes before the last '.' ahead of the brackets.
/// Names are kept as they are except '%' and '/' (written %25, %2F), a
/// name "." (%2E) and a group named "time" (written %74ime), so each maps
/// back to its column.
/// The file is byte-identical for the same calls (no object time stamps,
/// fixed chunk sizes), in the file format of HDF5 1.10 (h5py, MATLAB and
/// others read it with an HDF5 of 1.10 or later).
#ifndef SIDCAR_HDF5_WRITER_H
#define SIDCAR_HDF5_WRITER_H

#include <stdbool.h>

#include "sidcar/error.h"

typedef struct scH5Writer scH5Writer;

/// Rows a chunk of a dataset holds (8 KiB; a run's last chunk, partly
/// empty, takes the whole; a planned file of fewer rows has one chunk of
/// them, HDF5's rule for a fixed length), and rows buffered before they
/// are written, a chunk a dataset at a time. A chunk's write costs HDF5
/// about 6 us (CPU, warm) whatever its size, so its size sets a row's
/// cost: 932 columns, a row 12.5 us at 512 rows, 8.5 at 1024, 6.4 at 2048;
/// the file of the car's 6251 rows 50.7, 54.5 and 62.0 MB
/// (docs/benchmarks.md).
enum { SC_H5_CHUNK_ROWS = 1024, SC_H5_BUFFER_ROWS = SC_H5_CHUNK_ROWS };

/// Creates the temporary file for `path` with one dataset per column
/// (`descriptions[c]` may be NULL), empty and grown as rows come.
/// `option` names the option in messages, as sc_output_open's does. NULL
/// with err set on failure.
scH5Writer *sc_h5_create(const char *path, const char *option, int ncol,
                         const char *const *names,
                         const char *const *descriptions, scError *err);

/// Plans above this many rows are not made (their chunk index, 8 bytes a
/// chunk a dataset, would be made whole for a run that may stop early):
/// such a file is grown as sc_h5_create's.
enum { SC_H5_MAX_PLANNED_ROWS = 128 * SC_H5_CHUNK_ROWS };

/// sc_h5_create for a file of `rows` rows at most, known in advance (a run
/// of a fixed duration): each dataset made at that length, fixed (its
/// maximum length too), so that no row changes the datasets' headers; a
/// row past `rows` fails; a file committed with fewer rows (a run stopped
/// early) has its datasets cut to the rows written. rows <= 0 (unknown)
/// or above SC_H5_MAX_PLANNED_ROWS: sc_h5_create's file.
scH5Writer *sc_h5_create_planned(const char *path, const char *option,
                                 int ncol, const char *const *names,
                                 const char *const *descriptions,
                                 long rows, scError *err);

/// Appends one row: `values[c]` for column c.
bool sc_h5_row(scH5Writer *w, const double *values, scError *err);

/// Attributes, of column `col`'s dataset or of the root group (col = -1):
/// a text (UTF-8, variable length; NULL writes ""), texts (a 1-D array of
/// them), a double, doubles (a 1-D array) or an integer (64-bit).
bool sc_h5_attr_text(scH5Writer *w, int col, const char *key,
                     const char *value, scError *err);
bool sc_h5_attr_texts(scH5Writer *w, int col, const char *key, int n,
                      char *const *values, scError *err);
bool sc_h5_attr_double(scH5Writer *w, int col, const char *key, double value,
                       scError *err);
bool sc_h5_attr_doubles(scH5Writer *w, int col, const char *key, int n,
                        const double *values, scError *err);
bool sc_h5_attr_long(scH5Writer *w, int col, const char *key, long value,
                     scError *err);

/// The rows' end: writes the rows still buffered (a planned file's
/// datasets cut to them) and closes the datasets, leaving the root group's
/// attributes (col = -1) to write and the file to commit. Done by
/// sc_h5_commit when not before; where rows come on a thread of their
/// own, that thread may end them while another goes on (a second call
/// does nothing). A row or a dataset's attribute after it fails.
bool sc_h5_end_rows(scH5Writer *w, scError *err);

/// Ends the rows (sc_h5_end_rows) if not yet, closes the file and renames
/// it into place.
bool sc_h5_commit(scH5Writer *w, scError *err);

/// Frees the writer; removes the temporary file if not committed.
void sc_h5_destroy(scH5Writer *w);

#endif
