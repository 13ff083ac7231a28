// Collision geometry and contacts. The model's <collision> shapes become
// ODE geoms on their bodies; a ground plane (tilted by the road slope) is
// added on request. Moving geoms collide with the static world only (the
// ground and geoms of links fixed to the world), never with each other:
// the parts of a mechanism touch through its joints and bushings, not
// through their hulls. Collision meshes (STL, OBJ) become ODE trimeshes.
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include <stdlib.h>

#include "sidcar/mesh_file.h"
#include "sidcar/pose.h"
#include "sim_internal.h"

enum { kMaxContactsPerPair = 8 };

// A collision mesh: the file's triangles, scaled, as an ODE trimesh. The
// arrays stay with the simulation until it is destroyed (ODE keeps
// pointers into them).
static dGeomID make_trimesh(scSim *s, dSpaceID space, const scGeom *g,
                            scError *err, const char *path) {
  scTriMesh tm;
  if (!g->mesh_path || !sc_mesh_load(g->mesh_path, &tm, err)) {
    if (!g->mesh_path)
      sc_error_set(err, "%s:%d: collision mesh '%s' not found", path, g->line,
                   g->mesh_uri ? g->mesh_uri : "?");
    else
      sc_error_prefix(err, "collision mesh");
    return 0;
  }
  size_t nv = 3 * tm.ntri;
  double *v = malloc(3 * nv * sizeof *v);
  dTriIndex *idx = malloc(nv * sizeof *idx);
  int k = s->ntrimesh;
  dTriMeshDataID *d = realloc(s->trimesh, (size_t)(k + 1) * sizeof *d);
  if (d) s->trimesh = d;
  double **vv = d ? realloc(s->trimesh_vertices, (size_t)(k + 1) * sizeof *vv) : NULL;
  if (vv) s->trimesh_vertices = vv;
  dTriIndex **ii = vv ? realloc(s->trimesh_indices, (size_t)(k + 1) * sizeof *ii) : NULL;
  if (ii) s->trimesh_indices = ii;
  if (!v || !idx || !d || !vv || !ii || tm.ntri == 0) {
    sc_error_set(err, "%s:%d: collision mesh '%s': %s", path, g->line,
                 g->mesh_uri, tm.ntri ? "out of memory" : "no triangles");
    free(v);
    free(idx);
    sc_mesh_free(&tm);
    return 0;
  }
  for (size_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c) v[3 * i + c] = tm.vn[6 * i + c] * g->size[c];
    idx[i] = (dTriIndex)i;
  }
  sc_mesh_free(&tm);
  s->trimesh[k] = dGeomTriMeshDataCreate();
  s->trimesh_vertices[k] = v;
  s->trimesh_indices[k] = idx;
  s->ntrimesh = k + 1;
  dGeomTriMeshDataBuildDouble(s->trimesh[k], v, 3 * sizeof(double), (int)nv,
                              idx, (int)nv, 3 * sizeof(dTriIndex));
  return dCreateTriMesh(space, s->trimesh[k], NULL, NULL, NULL);
}

static dGeomID make_geom(scSim *s, dSpaceID space, const scGeom *g,
                         scError *err, const char *path) {
  switch (g->type) {
  case SC_GEOM_BOX:
    return dCreateBox(space, g->size[0], g->size[1], g->size[2]);
  case SC_GEOM_CYLINDER:
    return dCreateCylinder(space, g->size[0], g->size[1]);
  case SC_GEOM_SPHERE:
    return dCreateSphere(space, g->size[0]);
  case SC_GEOM_MESH:
    return make_trimesh(s, space, g, err, path);
  }
  return 0;
}

bool scs_build_collision(scSim *s, scError *err) {
  const scModel *m = s->model;
  // Tires find the road through collision (tire.c): a model with tires
  // always has the ground plane.
  bool ground = s->opt.ground || m->ntire > 0;
  if (m->ncollision == 0 && !ground) return true;
  s->moving_space = dSimpleSpaceCreate(0);
  s->static_space = dSimpleSpaceCreate(0);
  s->contacts = dJointGroupCreate(0);
  for (int i = 0; i < m->ncollision; ++i) {
    const scGeom *g = &m->collision[i];
    dBodyID body = scs_link_body(s, g->link);
    dGeomID id = make_geom(s, body ? s->moving_space : s->static_space, g,
                           err, m->path);
    if (!id) return false;
    if (body) {
      scPose in_body = sc_pose_mul(&s->link_in_body[g->link], &g->origin);
      dGeomSetBody(id, body);
      dGeomSetOffsetPosition(id, in_body.p[0], in_body.p[1], in_body.p[2]);
      dQuaternion q = {in_body.q[0], in_body.q[1], in_body.q[2], in_body.q[3]};
      dGeomSetOffsetQuaternion(id, q);
    } else {
      scPose w = sc_pose_mul(&s->link_zero[g->link], &g->origin);
      dGeomSetPosition(id, w.p[0], w.p[1], w.p[2]);
      dQuaternion q = {w.q[0], w.q[1], w.q[2], w.q[3]};
      dGeomSetQuaternion(id, q);
    }
  }
  if (ground) {
    // Normal of a road that rises towards +x by the slope angle.
    double a = s->opt.slope_rad;
    s->ground = dCreatePlane(s->static_space, -sin(a), 0.0, cos(a), 0.0);
  }
  return true;
}

static void near_callback(void *data, dGeomID g1, dGeomID g2) {
  scSim *s = data;
  dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
  if (b1 == b2) return;
  dContactGeom cg[kMaxContactsPerPair];
  int n = dCollide(g1, g2, kMaxContactsPerPair, cg, sizeof cg[0]);
  // Spring-damper contact: ERP and CFM from stiffness and damping.
  double h = s->opt.dt, k = s->opt.contact_k, c = s->opt.contact_c;
  for (int i = 0; i < n; ++i) {
    // A trimesh reports a corner once for every triangle that meets it:
    // duplicate contacts make the LCP degenerate, so keep one.
    bool seen = false;
    for (int j = 0; j < i && !seen; ++j) {
      double d2 = 0.0;
      for (int k2 = 0; k2 < 3; ++k2) {
        double d = cg[i].pos[k2] - cg[j].pos[k2];
        d2 += d * d;
      }
      seen = d2 < 1e-12; // 1 um
    }
    if (seen) continue;
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    ct.surface.mu = s->opt.contact_mu;
    ct.surface.soft_erp = h * k / (h * k + c);
    ct.surface.soft_cfm = 1.0 / (h * k + c);
    ct.geom = cg[i];
    // Friction axes along the slope for ground contacts: ODE's friction
    // pyramid then limits the sliding force to mu N exactly down the slope.
    const double *g = s->opt.gravity, *nrm = cg[i].normal;
    double gn = g[0] * nrm[0] + g[1] * nrm[1] + g[2] * nrm[2];
    double d[3] = {g[0] - gn * nrm[0], g[1] - gn * nrm[1], g[2] - gn * nrm[2]};
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (dl > 1e-9 * sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])) {
      ct.surface.mode |= dContactFDir1;
      for (int k2 = 0; k2 < 3; ++k2) ct.fdir1[k2] = d[k2] / dl;
    }
    dJointID j = dJointCreateContact(s->world, s->contacts, &ct);
    dJointAttach(j, b1, b2);
    s->ncontact_last++;
  }
}

void scs_collide(scSim *s) {
  s->ncontact_last = 0;
  if (!s->moving_space) return;
  dSpaceCollide2((dGeomID)s->moving_space, (dGeomID)s->static_space, s,
                 near_callback);
}

void scs_collision_destroy(scSim *s) {
  if (s->contacts) dJointGroupDestroy(s->contacts);
  if (s->moving_space) dSpaceDestroy(s->moving_space);
  if (s->static_space) dSpaceDestroy(s->static_space);
  for (int i = 0; i < s->ntrimesh; ++i) {
    dGeomTriMeshDataDestroy(s->trimesh[i]);
    free(s->trimesh_vertices[i]);
    free(s->trimesh_indices[i]);
  }
  free(s->trimesh);
  free(s->trimesh_vertices);
  free(s->trimesh_indices);
  s->trimesh = NULL;
  s->ntrimesh = 0;
  s->contacts = 0;
  s->moving_space = s->static_space = 0;
}
