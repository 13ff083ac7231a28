// Research prototype for issue 12 (SID in free motion), not product code
// and not built by CMake: the paper's SID (exact scheme) against a
// "reversal-referenced" strain integral on one channel, in four set-ups of
// the acceptance list (imposed sine from rest at 1..1000 Hz, a
// free 1 kg mass at resonance, free decay released from a deflection, two
// tones imposed). Build and run:
//   cc -O2 -o /tmp/p tools/research/sid_reversal_proto.c -lm
//   SZ=1 REST=1 /tmp/p 0.2     # the variant src/sid/sid.c implements
//   /tmp/p [rho [mid_first [use_last]]]   (env SZ: a decay starts from rest
//   at 0; REST: the rest position is the mean until 3 reversals)
// The candidate: y integrates x minus the motion's mean estimated from the
// last three major reversal points (exact for a geometric decay about a
// constant mean, the midpoint for a steady motion), and restarts (y minus
// its value at the extreme) at each major reversal; a reversal is major
// when x retreats from its extreme by rho x the excursion since the last
// major reversal (use_last: or of the last half-cycle's range). No omega_1,
// omega_2. Measured (tg = 0.2; "paper" with omega_1 = omega_2 = 1 % of the
// frequency):
//   rho  imposed 1..1000 Hz  resonance    decay ratios (exp(-pi tg) .533)  two tones 5 % / 30 %
//   paper 0.92..2.6          0.32..1.09   0.09 (over-damped)               0.96 / 0.54 (harmonic 4.4-5.2x)
//   0    0.995 every cycle   1.002 steady 0.455, 0.49, then 0.488 steady   0.79 / 0.07
//   0.2  ~1.0                ~1.0         0.28, 0.47, then 0.526 steady    0.96 / 0.09
//   0.5  1.000               1.000        0.04 (dies: see below)           0.96 / 0.53
// Single tones are solved by restarting at reversals; two tones at 30 %
// need a large rho, which detects a reversal late, and until three
// reversals are known the mean is a guess (released from a deflection it
// is the start point): the first half-cycles then over-damp. Either way
// the damping term sign(v) sqrt(|y v|) is a single frequency estimate
// sqrt(|v / y|) put on the whole velocity, so the harmonic is over-damped
// about 4x in every variant: a per-tone split needs another damping term
// (a filter bank of SID channels, or the Prony ladder of the issue's
// "Beyond").
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
typedef struct { double y, z, t, decay2; // paper
  // reversal
  double xr1, xr2, xr3, xext, yext, xrest; int dir; int nrev; int init; } St;
static double tg = 0.2, k = 1.0, w1 = 0.0, w2 = 0.0, rho = 0.5;
static int law = 0; // 0 paper, 1 reversal
static int start_zero = 1, mid_first = 0, use_last = 0;
static double sgn(double v){return (v>0)-(v<0);}
static double damp(St *s, double x, double v, double dt) {
  if (law == 0) {
    double e1 = exp(-w1*dt), p1 = w1>0 ? (1-e1)/w1 : dt;
    double e2 = exp(-w2*dt), p2 = w2>0 ? (1-e2)/w2 : dt;
    s->t += dt; s->decay2 = (s->t<=dt? 1.0: s->decay2) * e2;
    double zbar = 0;
    if (w2 > 0) { s->z = e2*s->z + p2*x; double n = 1 - s->decay2; zbar = s->z*w2/(n>1e-4?n:1e-4); }
    s->y = e1*s->y + p1*(x - zbar);
  } else {
    // major reversal: retreat from the extreme by rho x the excursion from the last reversal point
    if (!s->init) { s->init = 1; s->xr1 = s->xr2 = s->xr3 = s->xext = s->xrest = (start_zero ? 0 : x); }
    // the mean of the motion from the last three reversal points: exact for a
    // geometric decay or growth about a constant mean, the midpoint for a steady one
    double xmid;
    double d1 = s->xr1 - s->xr2, d2 = s->xr2 - s->xr3;
    if (s->nrev >= 3 && d1*d2 < 0 && fabs(d2) > 0) { double q = -d1/d2; q = q > 0 ? q : 0; xmid = (s->xr1 + q*s->xr2)/(1+q); }
    else if (s->nrev >= 2 && !getenv("REST")) xmid = 0.5*(s->xr1 + s->xr2);
    else if (getenv("REST")) xmid = s->xrest;
    else xmid = mid_first ? 0.5*(s->xr1 + x) : s->xr1;
    s->y += (x - xmid) * dt;
    if (s->dir >= 0 && x >= s->xext) { s->xext = x; s->yext = s->y; if (s->dir==0 && x > s->xr1) s->dir = 1; }
    if (s->dir <= 0 && x <= s->xext) { s->xext = x; s->yext = s->y; if (s->dir==0 && x < s->xr1) s->dir = -1; }
    double exc = fabs(s->xext - s->xr1), ret = fabs(x - s->xext);
    double last = (use_last && s->nrev >= 2) ? fabs(s->xr1 - s->xr2) : 0.0;
    if (s->dir != 0 && ret > rho*(exc > last ? exc : last) && ret > 0) {
      // reversal at xext
      s->xr3 = s->xr2; s->xr2 = s->xr1; s->xr1 = s->xext; s->y -= s->yext; s->dir = -s->dir; s->xext = x; s->yext = s->y; s->nrev++;
    }
  }
  return sgn(v)*sqrt(fabs(s->y*v))*k*tg;
}
// (a) imposed sine: loop energy per cycle / (pi k tg X^2), cycles 10..100
static void imposed(double f) {
  St s; memset(&s,0,sizeof s);
  double X = 1.0, w = 2*M_PI*f; int per = 400; double dt = 1.0/(f*per);
  double xp = 0, fp = 0, E = 0, lo = 1e9, hi = -1e9;
  for (int c = 0; c < 100; ++c) { E = 0;
    for (int i = 0; i < per; ++i) { double t = (c*per+i+1)*dt; double x = X*sin(w*t), v = X*w*cos(w*t);
      double fd = damp(&s, x, v, dt) + k*x; E += 0.5*(fd+fp)*(x-xp); xp = x; fp = fd; }
    if (c >= 9) { double r = E/(M_PI*k*tg*X*X); if (r<lo) lo=r; if (r>hi) hi=r; } }
  printf("  imposed %6g Hz: loop energy / pi k tg X^2 in cycles 10..100: %.4f .. %.4f\n", f, lo, hi);
}
// (b) free mass at resonance
static void resonance(double fn, double w1f) {
  St s; memset(&s,0,sizeof s);
  double m = 1, wn = 2*M_PI*fn; k = m*wn*wn; w1 = w2 = w1f*wn; double F0 = 1, dt = 1e-4;
  double x = 0, v = 0; int per = (int)llround(1/(fn*dt)); double amp[400]; double mx = 0, mn = 0;
  for (int c = 0; c < 400; ++c) { mx = -1e9; mn = 1e9;
    for (int i = 0; i < per; ++i) { double t = (c*per + i)*dt; double fd = damp(&s, x, v, dt);
      double a = (F0*sin(wn*t) - k*x - fd)/m; v += a*dt; x += v*dt; if (x>mx) mx=x; if (x<mn) mn=x; }
    amp[c] = 0.5*(mx-mn)/(F0/(k*tg)); }
  double lo=1e9,hi=-1e9; for (int c=49;c<400;++c){if(amp[c]<lo)lo=amp[c]; if(amp[c]>hi)hi=amp[c];}
  printf("  resonance %g Hz omega1 %g%%: amplitude / (F0/(k tg)) cycles 50..400: %.4f .. %.4f (c10 %.3f c30 %.3f)\n", fn, 100*w1f, lo, hi, amp[9], amp[29]);
  k = 1; w1 = w2 = 0;
}
// (c) free decay: ratio of successive peaks
static void decay(double fn) {
  St s; memset(&s,0,sizeof s); start_zero = getenv("SZ") ? 1 : 0;
  double m = 1, wn = 2*M_PI*fn; k = m*wn*wn; double dt = 1e-5; double x = 1e-3, v = 0, xp = x, xpp = x; double peaks[40]; int np = 0;
  for (long i = 0; i < (long)(20/(fn*dt)) && np < 40; ++i) { double fd = damp(&s, x, v, dt); double a = (-k*x - fd)/m; v += a*dt; xpp = xp; xp = x; x += v*dt; if (xp > xpp && xp >= x && xp > 0) peaks[np++] = xp; }
  start_zero = 1;
  printf("  decay %g Hz: ratios", fn); for (int i = 1; i < 16 && i < np; ++i) printf(" %.3f", peaks[i]/peaks[i-1]); printf("  (exp(-pi tg) = %.3f)\n", exp(-M_PI*tg));
  k = 1;
}
// (d) two tones imposed: f + 7f at a; dissipation split by least squares on each tone's velocity
static void twotone(double a) {
  St s; memset(&s,0,sizeof s); double f = 1, w = 2*M_PI*f; int per = 7000; double dt = 1/(f*per);
  double X1 = 1, X7 = a;
  double s11=0,s77=0,s17=0,b1=0,b7=0; double Etot = 0, xp = 0, fpv = 0;
  for (int c = 0; c < 60; ++c) for (int i = 0; i < per; ++i) { double t = (c*per+i+1)*dt;
    double x = X1*sin(w*t) + X7*sin(7*w*t), v1 = X1*w*cos(w*t), v7 = X7*7*w*cos(7*w*t);
    double fd = damp(&s, x, v1+v7, dt);
    if (c >= 20) { s11 += v1*v1; s77 += v7*v7; s17 += v1*v7; b1 += fd*v1; b7 += fd*v7; Etot += 0.5*(fd+fpv)*(x-xp); }
    xp = x; fpv = fd; }
  double det = s11*s77 - s17*s17, c1 = (b1*s77 - b7*s17)/det, c7 = (b7*s11 - b1*s17)/det;
  // energy per fundamental period of each tone: c_i pi w_i X_i^2; reference pi k tg X_i^2 (per cycle of tone i) -> per fund period: 7x for tone 7
  double e1 = c1*M_PI*w*X1*X1, e7 = c7*M_PI*7*w*X7*X7*7;
  double r1 = e1/(M_PI*k*tg*X1*X1), r7 = e7/(7*M_PI*k*tg*X7*X7);
  double rt = (Etot/40)/(M_PI*k*tg*X1*X1 + 7*M_PI*k*tg*X7*X7);
  printf("  two tones (7th at %g): fundamental %.3f, harmonic %.3f, total %.3f of the linear hysteretic reference\n", a, r1, r7, rt);
}
int main(int argc, char **argv) {
  if (argc > 1) rho = atof(argv[1]);
  if (argc > 2) mid_first = atoi(argv[2]);
  if (argc > 3) use_last = atoi(argv[3]);
  for (law = 0; law < 2; ++law) {
    printf("%s\n", law ? "reversal-referenced" : "paper (exact scheme)");
    w1 = w2 = 0.01*2*M_PI; for (double f = 1; f <= 1000; f *= 10) imposed(f); w1 = w2 = 0;
    resonance(10, 0.01); resonance(10, 0.02);
    w1 = w2 = 0.01*2*M_PI*5; decay(5); w1=w2=0.01*2*M_PI*20; decay(20); w1=w2=0.01*2*M_PI*80; decay(80); w1 = w2 = 0;
    w1 = w2 = 0.01*2*M_PI; twotone(0.05); twotone(0.3); w1=w2=0;
  }
}
