#include "wos/sim/replay_model.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <stdexcept>

namespace wos::sim {

namespace {

GeomShape shapeOf(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return GeomShape::Plane;
    case mjGEOM_SPHERE:
      return GeomShape::Sphere;
    case mjGEOM_CAPSULE:
      return GeomShape::Capsule;
    case mjGEOM_ELLIPSOID:
      return GeomShape::Ellipsoid;
    case mjGEOM_CYLINDER:
      return GeomShape::Cylinder;
    case mjGEOM_BOX:
      return GeomShape::Box;
    case mjGEOM_MESH:
      return GeomShape::Mesh;
    default:
      throw std::invalid_argument("no replay shape");  // height fields: not in wos's scenes
  }
}

// True if body b hangs below a free joint (the robot), false for the world and mocap bodies.
bool robotBody(const mjModel* m, int b) {
  for (; b > 0; b = m->body_parentid[b])
    for (int j = 0; j < m->body_jntnum[b]; ++j)
      if (m->jnt_type[m->body_jntadr[b] + j] == mjJNT_FREE) return true;
  return false;
}

}  // namespace

ReplayModel replayModel(const Simulation& sim) {
  const mjModel* m = sim.model();
  ReplayModel r;
  r.nq = m->nq;
  for (int b = 0; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    r.bodies.emplace_back(name != nullptr ? name : "");
  }
  std::vector<int> meshIndex(static_cast<std::size_t>(m->nmesh), -1);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] > 2 || m->geom_type[g] == mjGEOM_HFIELD) continue;
    if (m->geom_rgba[4 * g + 3] <= 0.0f) continue;  // invisible
    ReplayGeom rg;
    rg.name = sim.geomName(g);
    rg.shape = shapeOf(m->geom_type[g]);
    rg.size = Vec3(m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2]);
    rg.body = m->geom_bodyid[g];
    rg.position = Vec3(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    rg.orientation = Eigen::Quaterniond(m->geom_quat[4 * g], m->geom_quat[4 * g + 1],
                                        m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
    for (int c = 0; c < 4; ++c) rg.rgba(c) = m->geom_rgba[4 * g + c];
    rg.robot = robotBody(m, rg.body);
    if (rg.shape == GeomShape::Mesh) {
      const int id = m->geom_dataid[g];
      if (id < 0 || id >= m->nmesh) continue;
      if (meshIndex[static_cast<std::size_t>(id)] < 0) {
        ReplayMesh mesh;
        const int v0 = m->mesh_vertadr[id], nv = m->mesh_vertnum[id];
        const int f0 = m->mesh_faceadr[id], nf = m->mesh_facenum[id];
        mesh.vertices.assign(m->mesh_vert + 3 * v0, m->mesh_vert + 3 * (v0 + nv));
        mesh.faces.assign(m->mesh_face + 3 * f0, m->mesh_face + 3 * (f0 + nf));
        meshIndex[static_cast<std::size_t>(id)] = static_cast<int>(r.meshes.size());
        r.meshes.push_back(std::move(mesh));
      }
      rg.mesh = meshIndex[static_cast<std::size_t>(id)];
    }
    r.geoms.push_back(std::move(rg));
  }
  const char* frameNames[control::kFrameCount] = {"left_sole", "right_sole", "pelvis", "torso",
                                                  "head"};
  for (int f = 0; f < control::kFrameCount; ++f) {
    const int site = sim.layout().frameSite[static_cast<std::size_t>(f)];
    if (site < 0 || site >= m->nsite) continue;
    r.sites.push_back(
        {frameNames[f], m->site_bodyid[site],
         Vec3(m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2])});
  }
  return r;
}

void appendBodyPoses(Simulation& sim, double t, const Eigen::VectorXd& q, std::vector<float>& out) {
  const mjModel* m = sim.model();
  mjData* d = sim.data();
  if (q.size() != m->nq) throw std::invalid_argument("appendBodyPoses: q is not of size nq");
  std::copy(q.data(), q.data() + m->nq, d->qpos);
  sim.updateMovingObstacles(t);
  mj_kinematics(m, d);
  for (int b = 0; b < m->nbody; ++b) {
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(d->xpos[3 * b + i]));
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<float>(d->xquat[4 * b + i]));
  }
}

}  // namespace wos::sim
