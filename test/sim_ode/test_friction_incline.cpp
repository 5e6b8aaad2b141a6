// Coulomb friction (dContactApprox1): a foot-sized box on a 30 degree incline holds with mu 0.7
// (> tan 30 = 0.577) and slides with mu 0.3 at a = g (sin 30 - mu cos 30).
#include <gtest/gtest.h>

#include <ode/ode.h>

#include <cmath>

#include "contact_generator.h"
#include "ode_context.h"
#include "ode_terrain.h"

namespace {

using namespace pmpc::sim;

/// Distance travelled down the slope after `duration` seconds.
double slideDistance(double mu, double duration) {
  detail::ensureOdeInitialised();
  const double angle = M_PI / 6.0;
  const double dt = 1e-3;
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0.0, 0.0, -9.81);
  dSpaceID terrain = dSimpleSpaceCreate(nullptr);
  dSpaceID dynamic = dSimpleSpaceCreate(nullptr);
  dJointGroupID group = dJointGroupCreate(0);
  // Incline z = x tan(angle), normal n = (-sin, 0, cos); downhill is -x.
  const double n[3] = {-std::sin(angle), 0.0, std::cos(angle)};
  dGeomID plane = dCreatePlane(terrain, n[0], n[1], n[2], 0.0);
  detail::GeomTag terrainTag;
  dGeomSetData(plane, &terrainTag);

  const double size[3] = {0.06, 0.06, 0.04};
  dBodyID body = dBodyCreate(world);
  dMass mass;
  dMassSetBoxTotal(&mass, 0.5, size[0], size[1], size[2]);
  dBodySetMass(body, &mass);
  dMatrix3 rotation;
  dRFromAxisAndAngle(rotation, 0.0, 1.0, 0.0, -angle);  // box z axis along the plane normal
  dBodySetRotation(body, rotation);
  const double lift = 0.5 * size[2];
  dBodySetPosition(body, lift * n[0], lift * n[1], lift * n[2]);
  dGeomID geom = dCreateBox(dynamic, size[0], size[1], size[2]);
  dGeomSetBody(geom, body);
  detail::GeomTag robotTag;
  robotTag.kind = detail::GeomTag::Kind::Robot;
  dGeomSetData(geom, &robotTag);

  detail::ContactGenerator contacts({{1e6, 100.0}, mu, dt});
  for (int i = 0; i < static_cast<int>(duration / dt); ++i) {
    contacts.generate(world, group, dynamic, terrain);
    dWorldStep(world, dt);
  }
  const dReal* p = dBodyGetPosition(body);
  const double alongSlope = p[0] * std::cos(angle) + p[2] * std::sin(angle);  // uphill positive
  dJointGroupDestroy(group);
  dSpaceDestroy(dynamic);
  dSpaceDestroy(terrain);
  dWorldDestroy(world);
  return -alongSlope;
}

TEST(FrictionIncline, HoldsWithMu07) {
  EXPECT_LT(std::abs(slideDistance(0.7, 1.0)), 1e-3);
}

TEST(FrictionIncline, SlidesWithMu03AtTheCoulombAcceleration) {
  const double t = 0.5;
  const double a = 9.81 * (std::sin(M_PI / 6.0) - 0.3 * std::cos(M_PI / 6.0));
  EXPECT_NEAR(slideDistance(0.3, t), 0.5 * a * t * t, 0.05 * 0.5 * a * t * t);
}

}  // namespace
