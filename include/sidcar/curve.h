/// @file curve.h
/// Backbone curves spl(x) of a SID element (eq. 27 of the paper): the
/// elastic force as a function of deflection.
///
/// Units: x in m and force in N for a translational element; x in rad and
/// "force" in N m for a rotational one. Stiffnesses are then N/m or N m/rad.
#ifndef SIDCAR_CURVE_H
#define SIDCAR_CURVE_H

#include <stdbool.h>
#include <stddef.h>

#include "sidcar/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Which analytic form the curve has.
typedef enum scCurveKind {
  SC_CURVE_LINEAR = 0, ///< k x, plus the optional stops below
  SC_CURVE_TABLE = 1,  ///< tabulated (x, f), monotone cubic between points
} scCurveKind;

/// A progressive stop: force coef * max(0, d - gap)^exponent, where d is
/// the deflection into the stop (x for compression, -x for rebound).
typedef struct scStop {
  bool enabled;    ///< false: no stop on this side
  double gap;      ///< free travel before contact [m], any finite value
  double coef;     ///< coefficient [N/m^exponent], >= 0
  double exponent; ///< progression exponent [-], >= 1
} scStop;

/// A backbone curve. Value type except for the table arrays, which a curve
/// made by sc_curve_table() owns; release them with sc_curve_release().
typedef struct scCurve {
  scCurveKind kind;
  double k;            ///< linear stiffness [N/m] (LINEAR), >= 0
  scStop compression;  ///< stop for x > gap (LINEAR)
  scStop rebound;      ///< stop for x < -gap, pushes back positive (LINEAR)
  size_t count;        ///< number of table points (TABLE), >= 2
  double *x;           ///< table abscissae [m], strictly increasing
  double *f;           ///< table forces [N]
  double *slope;       ///< Fritsch-Carlson end/knot slopes [N/m]
  double table_f0;     ///< spl(0) of the table [N], set by sc_curve_table
} scCurve;

/// A linear curve f = k x with no stops.
scCurve sc_curve_linear(double k);

/// Builds a tabulated curve from `count` points (copied). Between points it
/// is the monotone piecewise cubic Hermite interpolant of Fritsch and
/// Carlson (monotone wherever the data are); outside, linear extrapolation
/// with the end slope. Returns false, with a message naming the point, if
/// count < 2, a value is not finite, or x is not strictly increasing.
bool sc_curve_table(scCurve *curve, const double *x, const double *f,
                    size_t count, scError *err);

/// Frees the table arrays of a curve made by sc_curve_table (no-op for
/// other curves); leaves a linear zero curve.
void sc_curve_release(scCurve *curve);

/// Checks every field; message names the parameter ("k", "stop gap", ...).
bool sc_curve_validate(const scCurve *curve, scError *err);

/// Elastic force spl(x) [N].
double sc_curve_force(const scCurve *curve, double x);

/// spl(0) [N] without a table search (0 for a linear curve unless a stop
/// with a negative gap is engaged at x = 0).
double sc_curve_force_at_zero(const scCurve *curve);

/// Force and tangent stiffness d spl/dx [N/m] at x, in one evaluation.
double sc_curve_eval(const scCurve *curve, double x, double *tangent);

/// The same, starting the table search at *hint (an interval index that
/// the caller keeps between calls, 0 at first) and updating it.
double sc_curve_eval_hint(const scCurve *curve, double x, double *tangent,
                          size_t *hint);

#ifdef __cplusplus
}
#endif

#endif
