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
#include "sidcar/alloc.h"
#include "sim_internal.h"

typedef struct Collision {
  scSim *sim;
  dSpaceID moving_space, static_space;
  dJointGroupID contacts;
  dGeomID ground;
  // Collision meshes: ODE's trimesh data and the arrays it points into.
  dTriMeshDataID *trimesh;
  double **trimesh_vertices;
  dTriIndex **trimesh_indices;
  int ntrimesh;
  int ncontact_last;
} Collision;

enum { kMaxContactsPerPair = 8 };

// A collision mesh: the file's triangles, scaled, as an ODE trimesh. The
// arrays stay with the simulation until it is destroyed (ODE keeps
// pointers into them).
static dGeomID make_trimesh(Collision *c, dSpaceID space, const scGeom *g,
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
  double *v = sc_calloc(3 * nv, sizeof *v);
  dTriIndex *idx = sc_calloc(nv, sizeof *idx);
  int k = c->ntrimesh;
  dTriMeshDataID *d = sc_realloc(c->trimesh, (size_t)(k + 1), sizeof *d);
  if (d) c->trimesh = d;
  double **vv = d ? sc_realloc(c->trimesh_vertices, (size_t)(k + 1), sizeof *vv) : NULL;
  if (vv) c->trimesh_vertices = vv;
  dTriIndex **ii = vv ? sc_realloc(c->trimesh_indices, (size_t)(k + 1), sizeof *ii) : NULL;
  if (ii) c->trimesh_indices = ii;
  if (!v || !idx || !d || !vv || !ii || tm.ntri == 0) {
    sc_error_set(err, "%s:%d: collision mesh '%s': %s", path, g->line,
                 g->mesh_uri, tm.ntri ? "out of memory" : "no triangles");
    free(v);
    free(idx);
    sc_mesh_free(&tm);
    return 0;
  }
  for (size_t i = 0; i < nv; ++i) {
    for (int a = 0; a < 3; ++a) v[3 * i + a] = tm.vn[6 * i + a] * g->size[a];
    idx[i] = (dTriIndex)i;
  }
  sc_mesh_free(&tm);
  c->trimesh[k] = dGeomTriMeshDataCreate();
  c->trimesh_vertices[k] = v;
  c->trimesh_indices[k] = idx;
  c->ntrimesh = k + 1;
  dGeomTriMeshDataBuildDouble(c->trimesh[k], v, 3 * sizeof(double), (int)nv,
                              idx, (int)nv, 3 * sizeof(dTriIndex));
  return dCreateTriMesh(space, c->trimesh[k], NULL, NULL, NULL);
}

static dGeomID make_geom(Collision *c, dSpaceID space, const scGeom *g,
                         scError *err, const char *path) {
  switch (g->type) {
  case SC_GEOM_BOX:
    return dCreateBox(space, g->size[0], g->size[1], g->size[2]);
  case SC_GEOM_CYLINDER:
    return dCreateCylinder(space, g->size[0], g->size[1]);
  case SC_GEOM_SPHERE:
    return dCreateSphere(space, g->size[0]);
  case SC_GEOM_MESH:
    return make_trimesh(c, space, g, err, path);
  }
  return 0;
}

static bool build(scSim *s, void **data, scError *err) {
  const scModel *m = s->model;
  Collision *c = sc_calloc(1, sizeof *c);
  *data = c;
  if (!c) {
    sc_error_set(err, "out of memory");
    return false;
  }
  c->sim = s;
  // Tires find the road through collision (tire.c): a model with tires
  // always has the ground plane.
  bool ground = s->opt.ground || m->ntire > 0;
  if (m->ncollision == 0 && !ground) return true;
  c->moving_space = dSimpleSpaceCreate(0);
  c->static_space = dSimpleSpaceCreate(0);
  c->contacts = dJointGroupCreate(0);
  for (int i = 0; i < m->ncollision; ++i) {
    const scGeom *g = &m->collision[i];
    dBodyID body = sc_sim_link_body(s, g->link);
    dGeomID id = make_geom(c, body ? c->moving_space : c->static_space, g,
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
    c->ground = dCreatePlane(c->static_space, -sin(a), 0.0, cos(a), 0.0);
  }
  return true;
}

static void near_callback(void *data, dGeomID g1, dGeomID g2) {
  Collision *c = data;
  scSim *s = c->sim;
  dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
  if (b1 == b2) return;
  dContactGeom cg[kMaxContactsPerPair];
  int n = dCollide(g1, g2, kMaxContactsPerPair, cg, sizeof cg[0]);
  // Spring-damper contact: ERP and CFM from stiffness and damping.
  double h = s->opt.dt, k = s->opt.contact_k, cd = s->opt.contact_c;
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
    ct.surface.soft_erp = h * k / (h * k + cd);
    ct.surface.soft_cfm = 1.0 / (h * k + cd);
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
    dJointID j = dJointCreateContact(s->world, c->contacts, &ct);
    dJointAttach(j, b1, b2);
    c->ncontact_last++;
  }
}

// Contacts of this step: moving geoms against the static ones.
static void before(scSim *s, void *data) {
  (void)s;
  Collision *c = data;
  c->ncontact_last = 0;
  if (!c->moving_space) return;
  dSpaceCollide2((dGeomID)c->moving_space, (dGeomID)c->static_space, c,
                 near_callback);
}

// The contact joints of the step go.
static void after(scSim *s, void *data) {
  (void)s;
  Collision *c = data;
  if (c->contacts) dJointGroupEmpty(c->contacts);
}

static void destroy(scSim *s, void *data) {
  (void)s;
  Collision *c = data;
  if (!c) return;
  if (c->contacts) dJointGroupDestroy(c->contacts);
  if (c->moving_space) dSpaceDestroy(c->moving_space);
  if (c->static_space) dSpaceDestroy(c->static_space);
  for (int i = 0; i < c->ntrimesh; ++i) {
    dGeomTriMeshDataDestroy(c->trimesh[i]);
    free(c->trimesh_vertices[i]);
    free(c->trimesh_indices[i]);
  }
  free(c->trimesh);
  free(c->trimesh_vertices);
  free(c->trimesh_indices);
  free(c);
}

// The run state (sidcar/sim_state.h): the last step's contact count (the
// contact joints themselves live one step).
static void save_state(const scSim *s, void *data, scStateWriter *w) {
  (void)s;
  Collision *c = data;
  SC_STATE_PUT(w, c->ncontact_last);
}

static bool load_state(scSim *s, void *data, scStateReader *r) {
  (void)s;
  Collision *c = data;
  return SC_STATE_GET(r, c->ncontact_last);
}

const scSimKind sc_kind_collision = {.name = "collision", .build = build,
                                     .before = before, .after = after,
                                     .destroy = destroy,
    .save = save_state, .load = load_state};

dSpaceID scs_collision_road(const scSim *s) {
  const Collision *c = sc_sim_kind_data(s, &sc_kind_collision);
  return c ? c->static_space : 0;
}

int sc_sim_contact_count(const scSim *s) {
  const Collision *c = sc_sim_kind_data(s, &sc_kind_collision);
  return c ? c->ncontact_last : 0;
}
