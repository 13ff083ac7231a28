// A slider's position and exact rate (see scSliderFrame in ode_sid.h).
#include <string.h>

#include "rotation.h"
#include "sidcar/slider_frame.h"

// ODE's rotation (row-major 3x4) as rotation.h's 3x3.
static void rot9(dBodyID b, double R[9]) {
  const dReal *r = dBodyGetRotation(b);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[3 * i + j] = (double)r[4 * i + j];
}

void sc_slider_frame_init(scSliderFrame *f, dJointID slider) {
  memset(f, 0, sizeof *f);
  f->joint = slider;
  f->body1 = dJointGetBody(slider, 0);
  f->body2 = dJointGetBody(slider, 1);
  f->x0 = (double)dJointGetSliderPosition(slider);
  if (!f->body1) return; // attached (0, body): ODE's own functions, below
  dVector3 ax;
  dJointGetSliderAxis(slider, ax);
  double a[3] = {ax[0], ax[1], ax[2]};
  const dReal *p1 = dBodyGetPosition(f->body1);
  double c[3] = {p1[0], p1[1], p1[2]};
  if (f->body2) {
    double R2[9];
    rot9(f->body2, R2);
    const dReal *p2 = dBodyGetPosition(f->body2);
    double d[3] = {c[0] - p2[0], c[1] - p2[1], c[2] - p2[2]};
    sc_rot_tmul_v(R2, a, f->axis2);
    sc_rot_tmul_v(R2, d, f->point2);
  } else {
    memcpy(f->axis2, a, sizeof a);
    memcpy(f->point2, c, sizeof c);
  }
}

void sc_slider_frame_read(const scSliderFrame *f, double *x, double *v) {
  if (!f->body1) { // a joint attached as (0, body): one body, no rotation term
    *x = (double)dJointGetSliderPosition(f->joint);
    *v = (double)dJointGetSliderPositionRate(f->joint);
    return;
  }
  const dReal *p1 = dBodyGetPosition(f->body1);
  const dReal *v1 = dBodyGetLinearVel(f->body1);
  double a[3], q[3], w2[3] = {0, 0, 0}, vq[3] = {0, 0, 0};
  if (f->body2) {
    double R2[9];
    rot9(f->body2, R2);
    const dReal *p2 = dBodyGetPosition(f->body2);
    const dReal *vb = dBodyGetLinearVel(f->body2);
    const dReal *wb = dBodyGetAngularVel(f->body2);
    double rq[3];
    sc_rot_mul_v(R2, f->axis2, a);
    sc_rot_mul_v(R2, f->point2, rq);
    for (int i = 0; i < 3; ++i) {
      q[i] = p2[i] + rq[i]; // the point of body2 where body1's centre was
      w2[i] = wb[i];
    }
    double wr[3];
    sc_vec3_cross(w2, rq, wr);
    for (int i = 0; i < 3; ++i) vq[i] = vb[i] + wr[i];
  } else {
    memcpy(a, f->axis2, sizeof a);
    memcpy(q, f->point2, sizeof q);
  }
  double r[3] = {p1[0] - q[0], p1[1] - q[1], p1[2] - q[2]};
  double dr[3] = {v1[0] - vq[0], v1[1] - vq[1], v1[2] - vq[2]};
  double wa[3];
  sc_vec3_cross(w2, a, wa);
  *x = f->x0 + sc_vec3_dot(a, r);
  *v = sc_vec3_dot(wa, r) + sc_vec3_dot(a, dr);
}
