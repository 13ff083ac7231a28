/// @file sid_ladder.h
/// The generalised Maxwell (Prony) ladder fitted to a constant loss
/// modulus over a band: the accepted linear time-domain stand-in for
/// hysteretic damping, offered beside SID as the scheme SC_SID_LADDER
/// (sid.h) so the two can be compared on the same model (docs/sid.md).
///
/// n arms, arm i a spring of weight a_i in series with a dashpot, relaxing
/// at rate r_i [1/s] (log-spaced over the band): for a deflection x the arm
/// lags by u_i, du_i/dt = r_i (x - u_i), and the damping force is
///   f_d = k_s tg(phi) sum_i a_i (x - u_i).
/// Its complex modulus over k_s tg(phi) is sum_i a_i i w / (i w + r_i):
/// the weights make the imaginary part 1 over the band (least squares), so
/// the loss modulus is k_s tg(phi) there. Kramers-Kronig: a causal linear
/// law with a constant loss modulus has a storage modulus that grows as
/// (2 / pi) ln(w) times it; the ladder's static stiffness is spl(x), its
/// dynamic stiffness grows with frequency (SID's does not). libm only.
#ifndef SIDCAR_SID_LADDER_H
#define SIDCAR_SID_LADDER_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Most arms a ladder may have.
#define SC_SID_LADDER_MAX 16
/// Arms of a ladder when a model does not say (scSidParams.states).
#define SC_SID_LADDER_STATES 8

/// Fits n arms (1..SC_SID_LADDER_MAX) to a unit imaginary part over the band
/// [lo, hi] [1/s] (0 < lo < hi): rates r_i log-spaced over the band widened
/// by a margin (the one of five tried that fits best with every weight
/// positive, so the ladder is passive), weights a_i by least squares on a
/// log grid. Deterministic. Returns false (outputs untouched) for bad
/// arguments or when no margin gives positive weights.
bool sc_sid_ladder_fit(double lo, double hi, int n, double rate[],
                       double weight[]);

/// The ladder's complex modulus over k_s tg(phi) at angular frequency w
/// [rad/s]: *re (storage, added to the spring's) and *im (loss).
void sc_sid_ladder_modulus(const double rate[], const double weight[], int n,
                           double w, double *re, double *im);

/// Advances the arms u[] over a step of dt [s] ending at deflection x with
/// rate v (x moving at v through the step: exact for a ramp), with the
/// step's factors e_i = exp(-r_i dt) and g_i = e_i dt - (1 - e_i) / r_i,
/// and returns sum_i a_i (x - u_i) (times k_s tg(phi): the damping force).
double sc_sid_ladder_step(const double weight[], const double e[],
                          const double g[], int n, double u[], double x,
                          double v);

#ifdef __cplusplus
}
#endif

#endif
