// sidcar:crank_torque: the mean and 2nd-order torque of an inline
// 4-cylinder engine on its crank hinge (scCrankTorque in model.h; the
// model is explained in docs/driveline.md).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ext.h"

bool sc_ext_crank_torque(scLoader *ld, const scXmlElem *e) {
  scModel *m = ld->m;
  static const char *const attrs[] = {"name", "joint", "cylinders",
                                      "gas_order2", "osc_mass",
                                      "crank_radius", NULL};
  static const unsigned kHinge =
      SC_TYPE_BIT(SC_JOINT_REVOLUTE) | SC_TYPE_BIT(SC_JOINT_CONTINUOUS);
  char ctx[300] = "sidcar:crank_torque";
  const char *n = sc_xml_attr(e, "name");
  if (n) snprintf(ctx, sizeof ctx, "sidcar:crank_torque '%.80s'", n);
  if (!sc_ld_known_attrs(ld, e, ctx, attrs, NULL) ||
      !sc_ld_known_children(ld, e, ctx, NULL))
    return false;
  char *name = NULL;
  if (!sc_ext_name(ld, e, ctx, NULL, &name)) return false;
  for (int i = 0; i < m->ncrank_torque; ++i) {
    if (strcmp(m->crank_torque[i].name, name) == 0) {
      free(name);
      return sc_ld_error(ld, e->line, "%s: a sidcar:crank_torque of that "
                         "name already exists (line %d)", ctx,
                         m->crank_torque[i].line);
    }
  }
  scCrankTorque *c =
      sc_ld_push(ld, &m->crank_torque, &m->ncrank_torque, sizeof *c);
  if (!c) {
    free(name);
    return false;
  }
  c->name = name;
  c->line = e->line;
  if (!sc_ext_joint(ld, e, ctx, "joint", kHinge, "revolute or continuous",
                    &c->joint))
    return false;
  double cyl = 4.0;
  if (!sc_ld_number(ld, e, ctx, "cylinders", false, &cyl)) return false;
  if (cyl != 4.0)
    return sc_ld_error(ld, e->line, "%s: 'cylinders' must be 4 (only the "
                       "inline 4-cylinder is modelled; got %g)", ctx, cyl);
  if (!sc_ld_number(ld, e, ctx, "gas_order2", true, &c->gas_order2) ||
      !sc_ld_number(ld, e, ctx, "osc_mass", true, &c->osc_mass) ||
      !sc_ld_number(ld, e, ctx, "crank_radius", true, &c->crank_radius))
    return false;
  if (!(c->gas_order2 >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'gas_order2' must be >= 0 (got %g)",
                       ctx, c->gas_order2);
  if (!(c->osc_mass >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'osc_mass' must be >= 0 (got %g "
                       "kg)", ctx, c->osc_mass);
  if (!(c->crank_radius >= 0.0))
    return sc_ld_error(ld, e->line, "%s: 'crank_radius' must be >= 0 (got %g "
                       "m)", ctx, c->crank_radius);
  return true;
}

void sc_ext_crank_torque_describe(const scModel *m, FILE *out) {
  if (m->ncrank_torque > 0)
    fprintf(out, "crank torques   %d\n", m->ncrank_torque);
  for (int i = 0; i < m->ncrank_torque; ++i)
    fprintf(out, "  crank_torque '%s' on joint '%s': inline 4, gas order 2 "
            "%g x mean, reciprocating %g kg at %g m\n",
            m->crank_torque[i].name, m->joint[m->crank_torque[i].joint].name,
            m->crank_torque[i].gas_order2, m->crank_torque[i].osc_mass,
            m->crank_torque[i].crank_radius);
}
