/// @file table_file.h
/// Numeric column files (displacement histories, force-deflection tables):
/// comma or whitespace separated, an optional header line (the first
/// non-blank line, if none of its fields is a number), '#' comments,
/// blank lines ignored. Every error names the file and line.
#ifndef SIDCAR_TABLE_FILE_H
#define SIDCAR_TABLE_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A table read from a file: rows x cols values, row-major.
typedef struct scTable {
  size_t rows;   ///< number of data rows
  size_t cols;   ///< number of columns
  double *value; ///< value[r * cols + c]
  size_t *line;  ///< 1-based source line of each row
} scTable;

/// Reads `path`, expecting exactly `cols` finite numbers a row; `names`
/// (cols strings) name the columns in messages. With `increasing_first`,
/// the first column must strictly increase from row to row. Needs at least
/// `min_rows` rows. On failure returns false with "path:line: ..." in err.
bool sc_table_read(const char *path, size_t cols, const char *const *names,
                   bool increasing_first, size_t min_rows, scTable *out,
                   scError *err);

/// Frees what sc_table_read allocated.
void sc_table_free(scTable *t);

/// Copies column c into dst (rows values).
void sc_table_column(const scTable *t, size_t c, double *dst);

#ifdef __cplusplus
}
#endif

#endif
