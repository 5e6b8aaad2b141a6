// Soft contact: ERP/CFM mapping, presets, and a sphere resting on / bouncing off ODE ground that
// must behave like the spring-damper (sink = m g / kp, natural period 2 pi sqrt(m / kp)).
#include <gtest/gtest.h>

#include <ode/ode.h>

#include <cmath>

#include "contact_generator.h"
#include "ode_context.h"
#include "ode_terrain.h"
#include "pmpc_sim/soft_contact.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;

TEST(SoftContact, ErpCfmReproduceTheSpringDamper) {
  const SoftContact contact{2e5, 40.0};
  const double dt = 1e-3;
  const ErpCfm soft = erpCfmFromSpringDamper(contact, dt);
  // ODE's equivalence: kp = ERP / (dt CFM), kd = (1 - ERP) / CFM.
  EXPECT_NEAR(soft.erp / (dt * soft.cfm), contact.kp, 1e-9 * contact.kp);
  EXPECT_NEAR((1.0 - soft.erp) / soft.cfm, contact.kd, 1e-9 * contact.kd);
}

TEST(SoftContact, PresetsOfTable21AndBadInput) {
  EXPECT_EQ(groundPreset("hard").kp, 1e6);
  EXPECT_EQ(groundPreset("hard").kd, 100.0);
  EXPECT_EQ(groundPreset("medium").kp, 1e5);
  EXPECT_EQ(groundPreset("medium").kd, 50.0);
  EXPECT_EQ(groundPreset("soft").kp, 1e4);
  EXPECT_EQ(groundPreset("soft").kd, 30.0);
  EXPECT_THROW(groundPreset("mud"), std::invalid_argument);
  EXPECT_THROW(erpCfmFromSpringDamper({-1e4, 30.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(erpCfmFromSpringDamper({1e4, -1.0}, 1e-3), std::invalid_argument);
  EXPECT_THROW(erpCfmFromSpringDamper({1e4, 30.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(erpCfmFromSpringDamper({std::nan(""), 30.0}, 1e-3), std::invalid_argument);
  try {
    erpCfmFromSpringDamper({-5.0, 1.0}, 1e-3);
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("kp"), std::string::npos);
  }
}

/// A sphere (a foot carrying a quarter of the robot) on flat ODE ground.
class SphereOnGround {
 public:
  SphereOnGround(const SoftContact& ground, double dt, double mass, double height)
      : terrain_(makeFlat()), contacts_({ground, 0.7, dt}), dt_(dt) {
    detail::ensureOdeInitialised();
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, -9.81);
    space_ = dSimpleSpaceCreate(nullptr);
    group_ = dJointGroupCreate(0);
    body_ = dBodyCreate(world_);
    dMass m;
    dMassSetSphereTotal(&m, mass, kRadius);
    dBodySetMass(body_, &m);
    dBodySetPosition(body_, 0.0, 0.0, height);
    geom_ = dCreateSphere(space_, kRadius);
    dGeomSetBody(geom_, body_);
    tag_.kind = detail::GeomTag::Kind::Robot;
    tag_.foot = 0;
    dGeomSetData(geom_, &tag_);
  }
  ~SphereOnGround() {
    dJointGroupDestroy(group_);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
  }
  void step() {
    contacts_.generate(world_, group_, space_, terrain_.space());
    dWorldStep(world_, dt_);
  }
  double penetration() const { return kRadius - dBodyGetPosition(body_)[2]; }
  double verticalForce() const {
    double f = 0.0;
    for (const auto& record : contacts_.records()) {
      f += record.feedback.f1[2];
    }
    return f;
  }
  std::size_t contactCount() const { return contacts_.records().size(); }

  static constexpr double kRadius = 0.03;

 private:
  detail::OdeTerrain terrain_;
  detail::ContactGenerator contacts_;
  double dt_;
  dWorldID world_;
  dSpaceID space_;
  dJointGroupID group_;
  dBodyID body_;
  dGeomID geom_;
  detail::GeomTag tag_;
};

TEST(SoftContact, SinkDepthIsWeightOverStiffnessOnEveryPreset) {
  const double mass = 13.0;
  for (const std::string& preset : groundPresetNames()) {
    const SoftContact ground = groundPreset(preset);
    for (const double dt : {0.5e-3, 1.25e-3, 2.5e-3}) {
      const double expectedSink = mass * 9.81 / ground.kp;
      SphereOnGround sim(ground, dt, mass, SphereOnGround::kRadius - expectedSink);
      for (int i = 0; i < static_cast<int>(1.5 / dt); ++i) {
        sim.step();
      }
      EXPECT_EQ(sim.contactCount(), 1U);
      EXPECT_NEAR(sim.penetration(), expectedSink, 1e-3 * expectedSink) << preset << " dt " << dt;
      EXPECT_NEAR(sim.verticalForce(), mass * 9.81, 1e-3 * mass * 9.81) << preset << " dt " << dt;
    }
  }
}

TEST(SoftContact, OscillationPeriodMatchesTheSpringMassSystem) {
  // Soft ground is nearly undamped for a 13 kg foot load: zeta = kd / (2 sqrt(kp m)) = 0.04.
  const double mass = 13.0;
  const SoftContact ground = groundPreset("soft");
  const double dt = 0.25e-3;
  const double sink = mass * 9.81 / ground.kp;
  // Start pressed in twice the static sink at rest: it oscillates about the static sink, never
  // leaving the ground (amplitude = sink).
  SphereOnGround sim(ground, dt, mass, SphereOnGround::kRadius - 2.0 * sink);
  std::vector<double> upCrossings;
  double previous = sim.penetration() - sink;
  for (int i = 1; i < static_cast<int>(0.8 / dt); ++i) {
    sim.step();
    const double now = sim.penetration() - sink;
    if (previous > 0.0 && now <= 0.0) {
      upCrossings.push_back(i * dt - dt * now / (now - previous));
    }
    previous = now;
  }
  ASSERT_GE(upCrossings.size(), 3U);
  const double measured = (upCrossings.back() - upCrossings.front()) / (upCrossings.size() - 1);
  const double omega = std::sqrt(ground.kp / mass);
  const double zeta = ground.kd / (2.0 * std::sqrt(ground.kp * mass));
  const double expected = 2.0 * M_PI / (omega * std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(measured, expected, 0.01 * expected);
}

}  // namespace
