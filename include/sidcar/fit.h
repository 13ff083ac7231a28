/// @file fit.h
/// SID parameters from measured data (`sidcar fit`, docs/fit.md): the
/// backbone, tg(phi), omega_1 and omega_2 of one channel, by least squares
/// through the rig's own simulation (MINPACK's Levenberg-Marquardt, from
/// Debian's cminpack), with 95 % confidence intervals from the Jacobian at
/// the solution.
///
/// Two kinds of data, alone or together:
/// - steady sine tests (a table of |K*| and loss angle against frequency,
///   amplitude and preload), each simulated by sc_rig_steady;
/// - force-displacement histories (t, x, f), each driven through the rig
///   from rest (sc_rig_drive) as the machine drove the specimen.
#ifndef SIDCAR_FIT_H
#define SIDCAR_FIT_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"
#include "sidcar/sid.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The backbone to fit.
typedef enum scFitBackbone {
  SC_FIT_LINEAR = 0, ///< k x
  SC_FIT_STOP = 1,   ///< k x + a compression stop (gap, coef, exp)
  SC_FIT_STOPS = 2,  ///< k x + compression and rebound stops
  SC_FIT_TABLE = 3,  ///< a table: the forces at fixed abscissae
} scFitBackbone;

/// "linear", "stop", "stops", "table", NULL: indexed by scFitBackbone.
extern const char *const sc_fit_backbone_names[];

/// One steady sine test.
typedef struct scFitPoint {
  double freq_hz;   ///< [Hz], > 0
  double amplitude; ///< [m], > 0
  double preload;   ///< static deflection about which it was shaken [m]
  double stiffness; ///< measured |K*| [N/m], > 0
  double loss_deg;  ///< measured loss angle [deg], in (0, 90)
  size_t line;      ///< source line, for messages and reports (0: none)
} scFitPoint;

/// One measured force-displacement history.
typedef struct scFitHistory {
  const char *name;        ///< for messages and reports
  size_t n;                ///< samples, >= 3
  const double *t, *x, *f; ///< [s], [m], [N]; t strictly increasing
  double t_from;           ///< residuals from this time on [s]
} scFitHistory;

enum {
  SC_FIT_TABLE_MAX = 24, ///< table nodes at most
  SC_FIT_MAX_PARAMS = SC_FIT_TABLE_MAX + 4,
};

/// One parameter of the fit. sc_fit_parameters makes the list for a
/// backbone; a caller may then set `value` (the start), `fixed`, and the
/// bounds `lo` < `hi` (both finite, or both infinite: none).
typedef struct scFitParam {
  char name[16];    ///< "k", "loss", "omega1", "omega2", "stop-gap", ...,
                    ///< "f1".."fN" (table forces)
  const char *unit; ///< "N/m", "-", "1/s", "m", "N/m^p", "N"
  double value;     ///< start (NAN: from the data); the fit on return
  bool fixed;       ///< held at `value`
  double lo, hi;    ///< bounds (-INF, INF: none)
  // On return:
  double ci_lo, ci_hi; ///< 95 % confidence interval (= value when fixed)
  /// 0 identified; 1 weakly (the interval spans more than a factor 2, or
  /// +-50 % of the value's scale for a signed one); 2 not at all (it has
  /// no effect on the residuals: a rank-deficient Jacobian).
  int identifiability;
} scFitParam;

/// What to fit to what.
typedef struct scFitProblem {
  scFitBackbone backbone;
  scSidScheme scheme;       ///< exact, paper or reversal
  scSidStiffness stiffness; ///< secant or tangent
  /// false (default): omega_2 = omega_1, the paper's eq. (26) and what a
  /// sidcar:sid without `omega2` means; one rate is fitted. true: both
  /// (the data rarely tell them apart: they act alike, near the lowest
  /// test frequencies only).
  bool omega2_free;
  size_t ntable;            ///< table nodes (SC_FIT_TABLE): 2..SC_FIT_TABLE_MAX
  double table_x[SC_FIT_TABLE_MAX]; ///< their abscissae [m], increasing;
                            ///< all 0: evenly over the data's range
  const scFitPoint *points;
  size_t npoints;
  const scFitHistory *histories;
  size_t nhistories;
  int samples_per_cycle;    ///< sine tests' simulation (0: 512)
  int max_evaluations;      ///< of the residuals a start, the Jacobian's
                            ///< differences included (0: 200 (free + 2))
} scFitProblem;

/// The result of sc_fit_run.
typedef struct scFitResult {
  scSidParams params;   ///< the fitted element (sc_fit_result_free)
  int nparam;
  scFitParam param[SC_FIT_MAX_PARAMS];
  bool converged;       ///< false: the evaluations ran out (exit 1)
  int evaluations;      ///< residual evaluations used
  double rms;           ///< RMS of all relative residuals [-]
  /// Per sine test: the fitted |K*| [N/m], loss angle [deg], and the
  /// relative residuals ln(K_fit / K) and ln(tg_fit / tg) [-].
  double *point_stiffness, *point_loss_deg, *point_res_k, *point_res_tg;
  /// Per history: the fitted force [N] (n - 1 values, the rig's rows) and
  /// the RMS of (f_fit - f) / RMS(f) over t >= t_from [-].
  double **history_f;
  double *history_rms;
  /// d ln tg(phi) / d ln f of the measured sine tests, least squares (0
  /// with fewer than two frequencies): SID's loss angle barely depends on
  /// frequency, a viscous damper's is proportional to it (slope 1).
  double loss_slope;
  /// True when the law does not describe the data: rms > SC_FIT_MISFIT.
  bool misfit;
} scFitResult;

/// The residual RMS above which the fit warns that SID does not describe
/// the data [-] (docs/fit.md: SID-made data with 1 % noise leave about
/// 1 %; a law that is wrong for the data leaves its own error).
#define SC_FIT_MISFIT 0.05

/// The parameters of a backbone's fit, in order: k (not for a table),
/// loss, omega1, omega2 (when free), the stops' gap, coef, exp, or the table's forces
/// f1..fN. Values NAN (from the data), none fixed, no bounds.
int sc_fit_parameters(const scFitProblem *pb, scFitParam *out);

/// The parameter with this name, or -1.
int sc_fit_param_index(const scFitParam *p, int n, const char *name);

/// Checks the problem and the parameters, fills the missing start values
/// from the data, runs the fit. False with a message (bad data or
/// parameters, a simulation that failed); a fit that did not converge
/// returns true with converged = false.
bool sc_fit_run(const scFitProblem *pb, const scFitParam *params, int nparam,
                scFitResult *out, scError *err);

/// The element with the parameters `value` (owns its table): what the fit
/// simulates. False with a message for values the law rejects.
bool sc_fit_element(const scFitProblem *pb, const scFitParam *params,
                    int nparam, scSidParams *out, scError *err);

void sc_fit_result_free(const scFitProblem *pb, scFitResult *r);

#ifdef __cplusplus
}
#endif

#endif
