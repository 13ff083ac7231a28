// The model's functions that do not load: lookups, degrees of freedom,
// zero-pose kinematics, run readiness, freeing (see sidcar/model.h).
#include <stdlib.h>
#include <string.h>

#include "sidcar/pose.h"
#include "sidcar/model.h"

#include "ext.h"

static void free_geoms(scGeom *g, int n) {
  for (int i = 0; g && i < n; ++i) {
    free(g[i].mesh_uri);
    free(g[i].mesh_path);
  }
  free(g);
}

void sc_model_free(scModel *m) {
  if (!m) return;
  sc_model_ext_free_all(m);
  for (int i = 0; m->link && i < m->nlink; ++i) free(m->link[i].name);
  for (int i = 0; m->joint && i < m->njoint; ++i) free(m->joint[i].name);
  free_geoms(m->visual, m->nvisual);
  free_geoms(m->collision, m->ncollision);
  for (int i = 0; m->sid && i < m->nsid; ++i) {
    free(m->sid[i].name);
    sc_curve_release(&m->sid[i].params.curve);
  }
  for (int i = 0; m->bushing && i < m->nbushing; ++i) {
    free(m->bushing[i].name);
    for (int c = 0; c < 6; ++c)
      sc_curve_release(&m->bushing[i].channel[c].curve);
  }
  for (int i = 0; m->loop && i < m->nloop; ++i) free(m->loop[i].name);
  for (int i = 0; m->gear && i < m->ngear; ++i) free(m->gear[i].name);
  for (int i = 0; m->drive && i < m->ndrive; ++i) free(m->drive[i].name);
  for (int i = 0; m->engine && i < m->nengine; ++i) free(m->engine[i].name);
  free(m->engine);
  for (int i = 0; m->crank_torque && i < m->ncrank_torque; ++i)
    free(m->crank_torque[i].name);
  for (int i = 0; m->tire && i < m->ntire; ++i) free(m->tire[i].name);
  free(m->tire);
  for (int i = 0; m->clutch && i < m->nclutch; ++i) free(m->clutch[i].name);
  free(m->clutch);
  for (int i = 0; m->damper && i < m->ndamper; ++i) {
    free(m->damper[i].name);
    sc_curve_release(&m->damper[i].curve);
  }
  free(m->damper);
  for (int i = 0; m->shaft && i < m->nshaft; ++i) {
    free(m->shaft[i].name);
    sc_curve_release(&m->shaft[i].params.curve);
  }
  free(m->shaft);
  for (int i = 0; m->brake && i < m->nbrake; ++i) free(m->brake[i].name);
  free(m->brake);
  for (int i = 0; m->rotors && i < m->nrotors; ++i) free(m->rotors[i].name);
  free(m->rotors);
  for (int i = 0; m->diag && i < m->ndiag; ++i) free(m->diag[i].message);
  free(m->link);
  free(m->joint);
  free(m->body);
  free(m->sid);
  free(m->bushing);
  free(m->loop);
  free(m->gear);
  free(m->drive);
  free(m->crank_torque);
  free(m->diag);
  free(m->path);
  free(m->name);
  free(m);
}

int sc_model_link_index(const scModel *m, const char *name) {
  for (int i = 0; i < m->nlink; ++i)
    if (strcmp(m->link[i].name, name) == 0) return i;
  return -1;
}

int sc_model_joint_index(const scModel *m, const char *name) {
  for (int i = 0; i < m->njoint; ++i)
    if (strcmp(m->joint[i].name, name) == 0) return i;
  return -1;
}

bool sc_model_root_is_world(const scModel *m) {
  return m->nlink > 0 && strcmp(m->link[0].name, "world") == 0;
}

bool sc_model_blocks_run(const scModel *m, scError *err) {
  for (int i = 0; i < m->ndiag; ++i) {
    if (m->diag[i].blocks_run) {
      sc_error_set(err, "%s", m->diag[i].message);
      return true;
    }
  }
  return false;
}

bool sc_model_loop_reduced(const scModel *m, int i) {
  const scLoopJoint *lp = &m->loop[i];
  return (lp->link1 >= 0 && m->body[m->link[lp->link1].body].reduced) ||
         (lp->link2 >= 0 && m->body[m->link[lp->link2].body].reduced);
}

int sc_model_dof(const scModel *m) {
  int dof = sc_model_root_is_world(m) || m->nlink == 0 ? 0 : 6;
  // A reduced engine's pistons and con-rods are no degrees of freedom:
  // their joints and loops count for nothing (the crank angle gives them).
  for (int j = 0; j < m->njoint; ++j) {
    if (m->body[m->link[m->joint[j].child].body].reduced) continue;
    switch (m->joint[j].type) {
    case SC_JOINT_FIXED: break;
    case SC_JOINT_REVOLUTE:
    case SC_JOINT_CONTINUOUS:
    case SC_JOINT_PRISMATIC: dof += 1; break;
    case SC_JOINT_PLANAR: dof += 3; break;
    case SC_JOINT_FLOATING: dof += 6; break;
    }
  }
  for (int i = 0; i < m->nloop; ++i) {
    if (sc_model_loop_reduced(m, i)) continue;
    switch (m->loop[i].type) {
    case SC_LOOP_REVOLUTE:
    case SC_LOOP_PRISMATIC: dof -= 5; break;
    case SC_LOOP_SPHERICAL: dof -= 3; break;
    case SC_LOOP_FIXED: dof -= 6; break;
    }
  }
  return dof;
}

void sc_model_link_poses_zero(const scModel *m, scPose *out) {
  if (m->nlink <= 0) return;
  // The loader puts every link after its parent; other orders take more
  // passes (at most one per link).
  bool *done = calloc((size_t)m->nlink, sizeof *done);
  for (int i = 0; i < m->nlink; ++i) out[i] = sc_pose_identity();
  if (!done) return;
  int left = m->nlink;
  for (int pass = 0; pass < m->nlink && left > 0; ++pass) {
    for (int i = 0; i < m->nlink; ++i) {
      if (done[i]) continue;
      int j = m->link[i].parent_joint;
      if (j < 0) {
        done[i] = true;
        --left;
        continue;
      }
      int p = m->joint[j].parent;
      if (p < 0 || p >= m->nlink || !done[p]) continue;
      out[i] = sc_pose_mul(&out[p], &m->joint[j].origin);
      done[i] = true;
      --left;
    }
  }
  free(done);
}
