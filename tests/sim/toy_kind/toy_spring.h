// A toy element kind added from outside the library, as a program would:
// a linear torsion spring on a hinge, torque = -k (angle - zero), with its
// zero angle the input toy_spring.<name>.zero and its torque recorded.
// One model file (toy_spring_model.c), one sim file (toy_spring_sim.c),
// and the row: the two register calls in toy_kind_test.c.
#ifndef TOY_SPRING_H
#define TOY_SPRING_H

#include <stdio.h>

#include "sidcar/model_ext.h"
#include "sidcar/sim_kind.h"

typedef struct ToySpringDef {
  char name[64];
  int joint;   // model joint index (a hinge)
  double k;    // [N m/rad]
} ToySpringDef;

bool toy_spring_register_model(void);
extern const scSimKind toy_spring_kind;

#endif
