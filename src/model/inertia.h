// The principal moments of an inertia (the model layer's checks and body
// merging). Internal to the model layer.
#ifndef SIDCAR_MODEL_INERTIA_H
#define SIDCAR_MODEL_INERTIA_H

/// Eigenvalues, ascending, of the symmetric 3x3 given as
/// (xx, xy, xz, yy, yz, zz): an inertia's principal moments.
void sc_sym3_eigenvalues(const double a[6], double ev[3]);

#endif
