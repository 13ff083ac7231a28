// Interpolation in a time table (sidcar/time_table.h): a binary search for
// the interval, then a step or a straight line.
#include "sidcar/time_table.h"

double sc_time_table_value(const scTimeTable *tab, double t, double *rate) {
  double unused;
  if (!rate) rate = &unused;
  *rate = 0.0;
  if (t <= tab->t[0]) return tab->v[0];
  if (t >= tab->t[tab->n - 1]) return tab->v[tab->n - 1];
  size_t lo = 0, hi = tab->n - 1;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (tab->t[mid] <= t) lo = mid;
    else hi = mid;
  }
  if (tab->interp == SC_INTERP_STEP) return tab->v[lo];
  double slope = (tab->v[hi] - tab->v[lo]) / (tab->t[hi] - tab->t[lo]);
  *rate = slope;
  return tab->v[lo] + slope * (t - tab->t[lo]);
}
