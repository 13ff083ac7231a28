/// @file time_table.h
/// A table of (t, value) points, interpolated linearly or held in steps:
/// the one interpolator of scenario inputs and table excitation signals.
#ifndef SIDCAR_TIME_TABLE_H
#define SIDCAR_TIME_TABLE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum scInterp {
  SC_INTERP_LINEAR = 0, ///< straight lines between points
  SC_INTERP_STEP = 1,   ///< each value holds until the next point
} scInterp;

/// Points t[0] < t[1] < ... (not owned), n >= 1; held constant before
/// the first and after the last.
typedef struct scTimeTable {
  scInterp interp;
  size_t n;
  const double *t; ///< [s]
  const double *v; ///< in the unit of the quantity
} scTimeTable;

/// Value at t [s], and its slope in *rate (NULL allowed; 0 outside the
/// table and for steps).
double sc_time_table_value(const scTimeTable *tab, double t, double *rate);

#ifdef __cplusplus
}
#endif

#endif
