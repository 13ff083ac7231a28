/// @file excitation.h
/// Time signals that drive a run: a shaker's displacement or a torque.
/// Sine, linear sine sweep, or a table (t, value) interpolated linearly.
#ifndef SIDCAR_EXCITATION_H
#define SIDCAR_EXCITATION_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum scSignalKind {
  SC_SIGNAL_CONSTANT = 0, ///< mean only
  SC_SIGNAL_SINE = 1,     ///< mean + amp r(t) sin(2 pi f0 t)
  SC_SIGNAL_SWEEP = 2,    ///< frequency f0 -> f1 linearly over sweep_s
  SC_SIGNAL_TABLE = 3,    ///< linear interpolation of (t, value) points
} scSignalKind;

/// A signal. Units are those of the quantity driven (m, rad, N m).
typedef struct scSignal {
  scSignalKind kind;
  double mean;          ///< offset
  double amp;           ///< amplitude
  double f0_hz, f1_hz;  ///< frequency (sweep: start and end) [Hz]
  double sweep_s;       ///< sweep duration [s]
  double ramp_s;        ///< amplitude rises linearly over this time [s]
  const double *t, *v;  ///< table points (not owned), t increasing
  size_t n;             ///< number of table points
} scSignal;

/// Value at t [s] and its time derivative (*rate, may be NULL). A sweep
/// holds f1 after sweep_s; a table holds its end values outside.
double sc_signal_value(const scSignal *s, double t, double *rate);

#ifdef __cplusplus
}
#endif

#endif
