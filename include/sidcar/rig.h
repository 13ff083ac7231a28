/// @file rig.h
/// The virtual test rig: a SID channel driven by an imposed displacement,
/// like an elastomer test machine, and the analysis of its steady cycles
/// (loop energy, dynamic stiffness, loss angle) beside the linear
/// complex-stiffness element (ISD, eq. 1 of the paper).
#ifndef SIDCAR_RIG_H
#define SIDCAR_RIG_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/sid.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The appendix's rising-amplitude sine, sampled at t = i / rate, i = 1..N
/// (the first sample is at 1/rate, not 0):
/// x = offset + amp sin(2 pi freq t) min(1, t / ramp).
typedef struct scRigSine {
  double freq_hz;    ///< frequency [Hz], > 0
  double amplitude;  ///< amplitude [m]
  double offset;     ///< static offset (preload) [m]
  double ramp_s;     ///< time over which the amplitude rises [s]; 0 = none
  double duration_s; ///< record length [s]; N = round(duration * rate)
  double rate_hz;    ///< samples per second [Hz], > 0
} scRigSine;

/// Number of samples N of the generator.
size_t sc_rig_sine_count(const scRigSine *g);

/// Fills t [s] and x [m] with the N samples.
void sc_rig_sine_fill(const scRigSine *g, double *t, double *x);

/// Drives one channel from rest (sc_sid_state_zero) through the samples
/// (t[i] [s], x[i] [m]), i = 0..n-1, as the paper's appendix does: for each
/// i < n-1 the velocity is the forward difference v[i] = (x[i+1]-x[i]) /
/// (t[i+1]-t[i]) [m/s], the state steps over dt = t[i+1]-t[i] from x[i],
/// and f[i] [N] is the total force. v, f (and y [m s], if not NULL) receive
/// n-1 values. Needs n >= 2 and t strictly increasing.
bool sc_rig_drive(const scSidParams *p, const double *t, const double *x,
                  size_t n, double *v, double *f, double *y, scError *err);

/// What the steady cycles of a rig run show.
typedef struct scRigSummary {
  size_t cycles;            ///< whole cycles analysed
  double t_begin, t_end;    ///< analysed window [s]
  double frequency_hz;      ///< cycle frequency [Hz]
  double mean;              ///< mean displacement [m]
  double amplitude;         ///< (max - min) / 2 of x [m]
  double loop_energy;       ///< loop area per cycle, closed integral f dx [J]
  double dynamic_stiffness; ///< |K*| of the first harmonics F1/X1 [N/m]
  double loss_angle_deg;    ///< arg K* [deg]
  double isd_stiffness;     ///< k of the ISD element: first-harmonic
                            ///< stiffness of the backbone alone [N/m]
  double isd_loop_energy;   ///< pi k tg(phi) X^2 [J]
  double isd_dynamic_stiffness; ///< k sqrt(1 + tg(phi)^2) [N/m]
  double isd_loss_angle_deg;    ///< atan(tg(phi)) [deg]
} scRigSummary;

/// Analyses the whole cycles of a rig run that lie at t >= t_from [s].
/// Cycles are delimited by upward crossings of x through its mean there.
/// frequency_hz > 0 fixes the analysis frequency (a generator's); 0
/// measures it from the crossings. t, x: n samples; f: the n-1 forces of
/// sc_rig_drive. Fails, with a message, if there is not one whole cycle.
bool sc_rig_analyze(const scSidParams *p, const double *t, const double *x,
                    const double *f, size_t n, double t_from,
                    double frequency_hz, scRigSummary *out, scError *err);


/// A steady sine test, as an elastomer test machine reports it: the
/// element rests at `preload` [m] (sc_sid_state_settled), then
/// x = preload + amplitude cos(2 pi freq t) is imposed for `cycles` cycles
/// of `samples_per_cycle` samples (the rig's forward-difference velocity),
/// and the last cycles (all but the first) are analysed. For the paper's
/// law (exact, paper) the strain integral and the moving average start
/// on their periodic solution (the fixed point of one period, which is
/// affine in them), so the element is on its steady cycle from the start:
/// no `5 / omega_1` of settling. The reversal law learns its reversal
/// points in the first cycle. Needs freq > 0, amplitude > 0,
/// samples_per_cycle >= 16, cycles >= 2.
bool sc_rig_steady(const scSidParams *p, double freq_hz, double amplitude,
                   double preload, int samples_per_cycle, int cycles,
                   scRigSummary *out, scError *err);

#ifdef __cplusplus
}
#endif

#endif
