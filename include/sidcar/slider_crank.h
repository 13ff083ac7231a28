/// @file slider_crank.h
/// Exact kinematics of one slider-crank (crank pin, con-rod, piston in its
/// bore) as functions of the crank angle, in any frame fixed to the block:
/// the positions of the piston's and the con-rod's centres of mass, the
/// con-rod's angle, and their first and second derivatives with respect
/// to the crank angle (so velocities are d/dtheta x omega and
/// accelerations d2/dtheta2 x omega^2 + d/dtheta x alpha). Pure C, libm
/// only (the engine layer). A reduced engine (docs/engine.md) carries its
/// pistons and con-rods with it.
#ifndef SIDCAR_SLIDER_CRANK_H
#define SIDCAR_SLIDER_CRANK_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/// The geometry at crank angle 0, in a frame fixed to the block [m].
typedef struct scSliderCrank {
  double axis_point[3]; ///< a point of the crank axis
  double axis[3];       ///< unit crank axis (the crank turns +theta about it)
  double pin0[3];       ///< crank pin (big-end) centre
  double gudgeon0[3];   ///< piston pin (small-end) centre
  double bore[3];       ///< unit bore direction, from the crank to the head
  double piston_com0[3];///< the piston's centre of mass
  double rod_com0[3];   ///< the con-rod's centre of mass
  double rod_length;    ///< |gudgeon0 - pin0| [m] (sc_slider_crank_init)
} scSliderCrank;

/// Where the parts are at one crank angle, and the derivatives.
typedef struct scSliderCrankPose {
  double piston[3], piston_d[3], piston_dd[3]; ///< piston COM [m], d/dtheta
                                               ///< [m/rad], d2 [m/rad^2]
  double rod[3], rod_d[3], rod_dd[3];          ///< con-rod COM, the same
  double beta, beta_d, beta_dd; ///< con-rod angle about the axis from its
                                ///< angle at theta 0 [rad], d/dtheta [-],
                                ///< d2/dtheta2 [1/rad]
  double slide, slide_d;        ///< piston pin travel along the bore from
                                ///< theta 0 [m], d/dtheta [m/rad]
} scSliderCrankPose;

/// Checks the geometry and completes it (unit axis and bore, rod length):
/// false with a reason in *why when the crank axis or bore is zero, the
/// bore is not normal to the axis (a planar mechanism), or the pin is on
/// the axis.
bool sc_slider_crank_init(scSliderCrank *g, const char **why);

/// The pose and its derivatives at crank angle theta [rad].
void sc_slider_crank_eval(const scSliderCrank *g, double theta,
                          scSliderCrankPose *out);

/// v rotated about the unit axis by angle [rad] (Rodrigues).
void sc_slider_crank_rotate(const double axis[3], double angle,
                            const double v[3], double out[3]);

#ifdef __cplusplus
}
#endif

#endif
