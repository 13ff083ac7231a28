// The fit's own parts (src/fit): the parameters' maps to the
// unconstrained u, the residuals and MINPACK's callback, the start values,
// the intervals. Not installed: fit.h is the face.
#ifndef SIDCAR_FIT_INTERNAL_H
#define SIDCAR_FIT_INTERNAL_H

#include "sidcar/fit.h"

// How a parameter maps to the unconstrained u.
typedef enum Kind {
  KIND_POSITIVE, // u = ln p
  KIND_SIGNED,   // u = p / scale
  KIND_ABOVE_1,  // u = ln(p - 1): a stop's exponent, >= 1
} Kind;

typedef struct Slot {
  Kind kind;
  double scale; // KIND_SIGNED: the value's typical size
} Slot;

// MINPACK's ftol and xtol: stop when an iteration lowers the sum of
// squares by less than this share, or moves u by less than this. A
// 1e-8 change of the sum of squares moves the parameters by about 1e-4 of
// their standard errors: far below what the data say.
#define SC_FIT_TOLERANCE 1e-8
// Finite-difference steps of the Jacobian in u (lm_function), a relative
// step of a positive parameter. The fit's forward 1e-6 finds the minimum
// to round-off (noise-free data: the appendix's loops to an RMS of
// 8e-8). The intervals need the data's curvature, not a sample's: the
// damping term sqrt(|y v|) has an infinite slope where y crosses zero at
// a sample, and a small step measures that one sample's slope, which
// J^T J squares. With forward steps of 1e-8, 1e-6 and 1e-4 the interval of
// omega_1 came out 9, 2 and (for force histories) 20 times too narrow
// against the profile of the sum of squares; central steps of 1e-2 (1 %
// of a positive parameter) agree with the profile.
#define SC_FIT_STEP 1e-6
#define SC_FIT_INTERVAL_STEP 1e-2

typedef struct Fit {
  const scFitProblem *pb;
  scFitParam *p; // working copy: values are set from u
  int np;
  int free_index[SC_FIT_MAX_PARAMS]; // u[j] is p[free_index[j]]
  Slot slot[SC_FIT_MAX_PARAMS];
  int nfree;
  double *history_scale; // RMS of each history's force [N]
  double *work_f;        // a history's simulated forces
  double *work_v;
  double *work_res; // 2 m: the Jacobian's base and stepped residuals
  double *work_u;   // n: the stepped parameters
  scError err;
  bool failed;
  bool nonfinite; // the last residuals were not finite
  int budget;     // evaluations allowed (the Jacobian's differences count)
  double jacobian_step; // finite-difference step in u
  bool central;          // central differences (the intervals)
  bool out_of_budget;
  int evaluations;
} Fit;

// fit_params.c
void fit_data_range(const scFitProblem *pb, double *lo, double *hi);
void fit_table_nodes(const scFitProblem *pb, double lo, double hi, double *x);
Kind fit_kind_of(const char *name);
double fit_to_u(const Slot *s, const scFitParam *p, double v);
double fit_from_u(const Slot *s, const scFitParam *p, double u);

// fit_start.c
void fit_fill_starts(const scFitProblem *pb, scFitParam *p, int n);

// fit_residual.c
size_t fit_count_residuals(const scFitProblem *pb);
bool fit_residuals(Fit *F, const scSidParams *e, double *res, scFitResult *r);
void fit_apply_u(Fit *F, const double *u);
bool fit_evaluate(Fit *F, int m, const double *u, double *res);
int fit_lm_function(void *ctx, int m, int n, const double *u, double *res,
                    double *fjac, int ldfjac, int iflag);

// fit_interval.c
/// The 95 % intervals and identifiability of the free parameters at the
/// solution u (sum of squares fsumsq): linearised, the rates by profile.
void fit_intervals(Fit *F, int m, double fsumsq, const double *u,
                   scFitParam *out);

#endif
