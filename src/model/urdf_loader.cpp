// The adapter between sidcar's C loader and the C++ libraries urdfdom and
// TinyXML (see urdf_adapter.h). Deliberately thin: it copies, it does not
// judge; every check is in C (urdf_check.c, urdf_tree.c, ext*.c).
#include "urdf_adapter.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace {

// --- TinyXML -> C element tree --------------------------------------------------

bool copy_element(const TiXmlElement *x, scXmlElem *parent) {
  scXmlElem *e = sc_xml_elem_new(parent, x->Value(), x->Row());
  if (!e) return false;
  for (const TiXmlAttribute *a = x->FirstAttribute(); a; a = a->Next())
    if (!sc_xml_attr_add(e, a->Name(), a->Value())) return false;
  for (const TiXmlNode *c = x->FirstChild(); c; c = c->NextSibling()) {
    if (const TiXmlElement *ce = c->ToElement()) {
      if (!copy_element(ce, e)) return false;
    } else if (const TiXmlText *t = c->ToText()) {
      if (!sc_xml_text_append(e, t->Value())) return false;
    }
  }
  return true;
}

scXmlElem *read_tree(const char *xml, size_t len, const char *name,
                     scError *err) {
  std::string text(xml, len);
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    std::string what = doc.ErrorDesc() ? doc.ErrorDesc() : "parse error";
    if (doc.ErrorId() == TiXmlBase::TIXML_ERROR_DOCUMENT_EMPTY)
      what = "the file has no XML element";
    while (!what.empty() && (what.back() == '.' || what.back() == ' '))
      what.pop_back();
    if (!what.empty() && what[0] >= 'A' && what[0] <= 'Z')
      what[0] = static_cast<char>(what[0] - 'A' + 'a');
    int row = doc.ErrorRow() > 0 ? doc.ErrorRow() : 1;
    sc_error_set(err, "%s:%d: malformed XML: %s", name, row, what.c_str());
    return nullptr;
  }
  scXmlElem *root = sc_xml_elem_new(nullptr, "#document", 0);
  if (!root) {
    sc_error_set(err, "%s: out of memory", name);
    return nullptr;
  }
  for (const TiXmlElement *e = doc.FirstChildElement(); e;
       e = e->NextSiblingElement()) {
    if (!copy_element(e, root)) {
      sc_xml_free(root);
      sc_error_set(err, "%s: out of memory", name);
      return nullptr;
    }
  }
  return root;
}

// --- urdfdom -> model values ---------------------------------------------------------

// Keeps urdfdom's console output: its errors become our message.
class Capture : public console_bridge::OutputHandler {
 public:
  std::string errors;
  void log(const std::string &text, console_bridge::LogLevel level,
           const char *, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!errors.empty()) errors += "; ";
    errors += text;
  }
};

class CaptureScope {
 public:
  explicit CaptureScope(Capture *c) { console_bridge::useOutputHandler(c); }
  ~CaptureScope() { console_bridge::restorePreviousOutputHandler(); }
  CaptureScope(const CaptureScope &) = delete;
  CaptureScope &operator=(const CaptureScope &) = delete;
};

scPose to_pose(const urdf::Pose &p) {
  scPose out;
  out.p[0] = p.position.x;
  out.p[1] = p.position.y;
  out.p[2] = p.position.z;
  out.q[0] = p.rotation.w;
  out.q[1] = p.rotation.x;
  out.q[2] = p.rotation.y;
  out.q[3] = p.rotation.z;
  return out;
}

// Fills g from urdfdom's geometry; false when out of memory.
bool to_geom(const urdf::GeometrySharedPtr &geo, const urdf::Pose &origin,
             int link, scGeom *g) {
  std::memset(g, 0, sizeof *g);
  g->origin = to_pose(origin);
  g->link = link;
  for (double &c : g->rgba) c = 1.0;
  switch (geo->type) {
  case urdf::Geometry::BOX: {
    auto b = std::static_pointer_cast<urdf::Box>(geo);
    g->type = SC_GEOM_BOX;
    g->size[0] = b->dim.x;
    g->size[1] = b->dim.y;
    g->size[2] = b->dim.z;
    break;
  }
  case urdf::Geometry::CYLINDER: {
    auto c = std::static_pointer_cast<urdf::Cylinder>(geo);
    g->type = SC_GEOM_CYLINDER;
    g->size[0] = c->radius;
    g->size[1] = c->length;
    break;
  }
  case urdf::Geometry::SPHERE: {
    auto s = std::static_pointer_cast<urdf::Sphere>(geo);
    g->type = SC_GEOM_SPHERE;
    g->size[0] = s->radius;
    break;
  }
  case urdf::Geometry::MESH: {
    auto s = std::static_pointer_cast<urdf::Mesh>(geo);
    g->type = SC_GEOM_MESH;
    g->size[0] = s->scale.x;
    g->size[1] = s->scale.y;
    g->size[2] = s->scale.z;
    g->mesh_uri = strdup(s->filename.c_str());
    if (!g->mesh_uri) return false;
    break;
  }
  }
  return true;
}

template <typename T>
size_t count_geoms(const std::vector<std::shared_ptr<T>> &v) {
  size_t n = 0;
  for (const auto &g : v) n += (g && g->geometry) ? 1 : 0;
  return n;
}

bool fill(const urdf::ModelInterface &u, scModel *m, scError *err) {
  // links: inertial, then geometry (allocated once)
  size_t nvis = 0, ncol = 0;
  for (int i = 0; i < m->nlink; ++i) {
    urdf::LinkConstSharedPtr L = u.getLink(m->link[i].name);
    if (!L) {
      sc_error_set(err, "urdfdom has no link '%.80s'", m->link[i].name);
      return false;
    }
    nvis += count_geoms(L->visual_array);
    ncol += count_geoms(L->collision_array);
  }
  m->visual = static_cast<scGeom *>(std::calloc(nvis + 1, sizeof(scGeom)));
  m->collision =
      static_cast<scGeom *>(std::calloc(ncol + 1, sizeof(scGeom)));
  if (!m->visual || !m->collision) {
    sc_error_set(err, "out of memory");
    return false;
  }
  for (int i = 0; i < m->nlink; ++i) {
    urdf::LinkConstSharedPtr L = u.getLink(m->link[i].name);
    scLink *l = &m->link[i];
    if (L->inertial) {
      const urdf::Inertial &in = *L->inertial;
      l->has_inertial = true;
      l->mass = in.mass;
      l->inertial = to_pose(in.origin);
      double a[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
      std::memcpy(l->inertia, a, sizeof a);
    } else {
      l->inertial = to_pose(urdf::Pose());
    }
    l->visual_first = m->nvisual;
    for (const auto &v : L->visual_array) {
      if (!v || !v->geometry) continue;
      if (!to_geom(v->geometry, v->origin, i, &m->visual[m->nvisual++]))
        return false;
    }
    l->visual_count = m->nvisual - l->visual_first;
    l->collision_first = m->ncollision;
    for (const auto &c : L->collision_array) {
      if (!c || !c->geometry) continue;
      if (!to_geom(c->geometry, c->origin, i,
                   &m->collision[m->ncollision++]))
        return false;
    }
    l->collision_count = m->ncollision - l->collision_first;
  }
  for (int j = 0; j < m->njoint; ++j) {
    scJoint *J = &m->joint[j];
    urdf::JointConstSharedPtr uj = u.getJoint(J->name);
    if (!uj || uj->parent_link_name != m->link[J->parent].name ||
        uj->child_link_name != m->link[J->child].name) {
      sc_error_set(err, "urdfdom reads joint '%.80s' differently",
                   J->name);
      return false;
    }
    switch (uj->type) {
    case urdf::Joint::REVOLUTE: J->type = SC_JOINT_REVOLUTE; break;
    case urdf::Joint::CONTINUOUS: J->type = SC_JOINT_CONTINUOUS; break;
    case urdf::Joint::PRISMATIC: J->type = SC_JOINT_PRISMATIC; break;
    case urdf::Joint::FLOATING: J->type = SC_JOINT_FLOATING; break;
    case urdf::Joint::PLANAR: J->type = SC_JOINT_PLANAR; break;
    case urdf::Joint::FIXED: J->type = SC_JOINT_FIXED; break;
    default:
      sc_error_set(err, "urdfdom gives joint '%.80s' an unknown type",
                   J->name);
      return false;
    }
    J->origin = to_pose(uj->parent_to_joint_origin_transform);
    J->axis[0] = uj->axis.x;
    J->axis[1] = uj->axis.y;
    J->axis[2] = uj->axis.z;
    if (uj->limits) {
      J->has_limits = true;
      J->lower = uj->limits->lower;
      J->upper = uj->limits->upper;
      J->effort = uj->limits->effort;
      J->velocity = uj->limits->velocity;
    }
    if (uj->dynamics) {
      J->damping = uj->dynamics->damping;
      J->friction = uj->dynamics->friction;
    }
  }
  return true;
}

}  // namespace

extern "C" scXmlElem *sc_tinyxml_read(const char *xml, size_t len,
                                      const char *name, scError *err) {
  try {
    return read_tree(xml, len, name, err);
  } catch (const std::exception &e) {
    sc_error_set(err, "%s: cannot read the XML: %s", name, e.what());
  } catch (...) {
    sc_error_set(err, "%s: cannot read the XML", name);
  }
  return nullptr;
}

extern "C" bool sc_urdfdom_read(const char *xml, size_t len, scModel *m,
                                scError *err) {
  try {
    Capture capture;
    urdf::ModelInterfaceSharedPtr model;
    {
      CaptureScope scope(&capture);
      model = urdf::parseURDF(std::string(xml, len));
    }
    if (!model) {
      sc_error_set(err, "%s", capture.errors.empty()
                                  ? "urdfdom rejects the file"
                                  : capture.errors.c_str());
      return false;
    }
    return fill(*model, m, err);
  } catch (const std::exception &e) {
    sc_error_set(err, "urdfdom fails: %s", e.what());
  } catch (...) {
    sc_error_set(err, "urdfdom fails");
  }
  return false;
}
