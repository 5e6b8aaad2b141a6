#include "contact_generator.h"

#include <cmath>
#include <stdexcept>

#include "ode_terrain.h"

namespace pmpc::sim::detail {

ContactGenerator::ContactGenerator(const ContactModel& model) {
  records_.reserve(kCapacity);
  setModel(model);
}

void ContactGenerator::setModel(const ContactModel& model) {
  if (!(model.mu >= 0.0) || !std::isfinite(model.mu)) {
    throw std::invalid_argument("contact: friction coefficient mu must be finite and >= 0");
  }
  const ErpCfm soft = erpCfmFromSpringDamper(model.ground, model.dt);  // validates kp, kd, dt
  model_ = model;
  surface_ = dSurfaceParameters{};
  surface_.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  surface_.mu = model.mu;
  surface_.soft_erp = soft.erp;
  surface_.soft_cfm = soft.cfm;
}

void ContactGenerator::generate(dWorldID world, dJointGroupID group, dSpaceID dynamicSpace,
                                dSpaceID terrainSpace) {
  dJointGroupEmpty(group);
  records_.clear();
  world_ = world;
  group_ = group;
  dSpaceCollide2(reinterpret_cast<dGeomID>(dynamicSpace), reinterpret_cast<dGeomID>(terrainSpace),
                 this, &ContactGenerator::nearCallback);
}

void ContactGenerator::nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<ContactGenerator*>(data);
  if (dGeomIsSpace(a) != 0 || dGeomIsSpace(b) != 0) {
    dSpaceCollide2(a, b, data, &ContactGenerator::nearCallback);
    return;
  }
  const GeomTag* tagA = tagOf(a);
  const GeomTag* tagB = tagOf(b);
  const bool aIsTerrain = tagA == nullptr || tagA->kind == GeomTag::Kind::Terrain;
  const bool bIsTerrain = tagB == nullptr || tagB->kind == GeomTag::Kind::Terrain;
  if (aIsTerrain == bIsTerrain) {
    return;  // only dynamic-versus-terrain contacts
  }
  if (aIsTerrain) {
    self->addContacts(b, a);
  } else {
    self->addContacts(a, b);
  }
}

void ContactGenerator::addContacts(dGeomID dynamicGeom, dGeomID terrainGeom) {
  dContactGeom contacts[kMaxPerPair];
  const int count = dCollide(dynamicGeom, terrainGeom, kMaxPerPair, contacts, sizeof(dContactGeom));
  if (count <= 0) {
    return;
  }
  const GeomTag* tag = tagOf(dynamicGeom);
  const int foot = tag != nullptr ? tag->foot : -1;
  int first = 0;
  int last = count;
  if (foot >= 0) {  // one point per foot per terrain face: keep the deepest
    for (int i = 1; i < count; ++i) {
      if (contacts[i].depth > contacts[first].depth) {
        first = i;
      }
    }
    last = first + 1;
  }
  dBodyID body = dGeomGetBody(dynamicGeom);
  for (int i = first; i < last; ++i) {
    if (records_.size() >= kCapacity) {
      ++overflow_;
      return;
    }
    dContact contact{};
    contact.surface = surface_;
    contact.geom = contacts[i];
    // dCollide(o1 = dynamic, o2 = terrain): moving o1 along the normal by `depth` separates
    // them, i.e. the normal points from the terrain into the robot; body2 = 0 is the static world.
    dJointID joint = dJointCreateContact(world_, group_, &contact);
    dJointAttach(joint, body, nullptr);
    ContactRecord& record = records_.emplace_back();
    record.joint = joint;
    record.body = body;
    record.foot = foot;
    record.depth = contacts[i].depth;
    record.position = Eigen::Vector3d(contacts[i].pos[0], contacts[i].pos[1], contacts[i].pos[2]);
    record.normal =
        Eigen::Vector3d(contacts[i].normal[0], contacts[i].normal[1], contacts[i].normal[2]);
    dJointSetFeedback(joint, &record.feedback);
  }
}

}  // namespace pmpc::sim::detail
