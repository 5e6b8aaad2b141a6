// Segway model (thesis ch. 4.4.1): equilibrium, energy, Jacobians against finite differences.

#include <cmath>

#include <gtest/gtest.h>

#include "pmpc_segway/segway_clf.h"
#include "pmpc_segway/segway_model.h"

using namespace pmpc::segway;

namespace {

/// Energy from the geometry (COM position differentiated by hand), independent of the mass
/// matrix used by the model: frame COM p = [r + a cos + c sin, R + c cos - a sin].
double energyFromGeometry(const SegwayParameters& p, const Vector4& x) {
  const double th = x[1], rd = x[2], thd = x[3];
  const double a = p.comForward, c = p.comUp;
  const double vx = rd + (-a * std::sin(th) + c * std::cos(th)) * thd;
  const double vy = (-c * std::sin(th) - a * std::cos(th)) * thd;
  const double height = p.wheelRadius + c * std::cos(th) - a * std::sin(th);
  const double wheels = 0.5 * 2.0 * p.wheelMass * rd * rd +
                        0.5 * 2.0 * p.wheelInertia * std::pow(rd / p.wheelRadius, 2);
  const double frame =
      0.5 * p.frameMass * (vx * vx + vy * vy) + 0.5 * p.framePitchInertia * thd * thd;
  return wheels + frame + p.frameMass * p.gravity * height +
         2.0 * p.wheelMass * p.gravity * p.wheelRadius;
}

}  // namespace

TEST(SegwayModel, UnforcedEquilibriumAtAtanMinusAOverC) {
  const SegwayParameters p;
  const double thetaE = equilibriumPitch(p);
  EXPECT_NEAR(thetaE, 0.138, 5e-4);
  EXPECT_NEAR(thetaE, std::atan(0.023227188 / 0.166845864), 1e-12);
  const Vector4 xDot = flowMap(p, Vector4(0.3, thetaE, 0.0, 0.0), 0.0);
  EXPECT_LT(xDot.norm(), 1e-12);
  // Unstable: leaning further forward than theta_e accelerates the fall forward.
  EXPECT_GT(flowMap(p, Vector4(0.0, thetaE + 0.01, 0.0, 0.0), 0.0)[3], 0.0);
  EXPECT_LT(flowMap(p, Vector4(0.0, thetaE - 0.01, 0.0, 0.0), 0.0)[3], 0.0);
  // Positive current drives the wheels forward and pitches the frame backward (reaction).
  Vector4 f, g;
  controlAffineDynamics(p, Vector4(0.0, thetaE, 0.0, 0.0), f, g);
  EXPECT_GT(g[2], 0.0);
  EXPECT_LT(g[3], 0.0);
}

TEST(SegwayModel, EnergyConservedWithoutFrictionAndInput) {
  const SegwayParameters p;
  Vector4 x(0.0, 0.4, 0.5, -1.0);
  const double e0 = energyFromGeometry(p, x);
  double maxDrift = 0.0;
  for (int k = 0; k < 200; ++k) {
    x = simulateInterval(p, x, 0.0, 0.01, 10);
    maxDrift = std::max(maxDrift, std::abs(energyFromGeometry(p, x) - e0));
    // The model's own energy differs from the geometric one by a constant only.
    EXPECT_NEAR(
        mechanicalEnergy(p, x) - energyFromGeometry(p, x),
        -2.0 * p.wheelMass * p.gravity * p.wheelRadius - p.frameMass * p.gravity * p.wheelRadius,
        1e-9);
  }
  EXPECT_LT(maxDrift, 1e-7 * std::abs(e0));
  EXPECT_GT(std::abs(x[1] - 0.4), 0.1);  // it did move
}

TEST(SegwayModel, FrictionDissipatesEnergy) {
  SegwayParameters p;
  p.viscousFriction = 0.5;
  p.dryFriction = 0.2;
  Vector4 x(0.0, 0.2, 1.0, 0.5);
  double e = energyFromGeometry(p, x);
  for (int k = 0; k < 100; ++k) {
    x = simulateInterval(p, x, 0.0, 0.01, 10);
    const double next = energyFromGeometry(p, x);
    EXPECT_LE(next, e + 1e-9);
    e = next;
  }
}

TEST(SegwayModel, JacobiansMatchFiniteDifferences) {
  SegwayParameters p;
  p.viscousFriction = 0.1;
  p.dryFriction = 0.05;
  p.dryVelocityScale = 0.5;
  const SegwayClf clf(p, ClfSettings{});
  ClfSettings weak;
  weak.thesisDecay = false;
  const SegwayClf clfWeak(p, weak);
  const double dt = 0.01, eps = 1e-6;
  for (const Vector4& x : {Vector4(0.1, 0.3, -0.4, 0.7), Vector4(-1.0, -0.5, 2.0, -1.5)}) {
    for (double u : {-7.0, 3.0}) {
      Matrix4 A;
      Vector4 B;
      eulerStepJacobian(p, x, u, dt, A, B);
      for (const SegwayClf* c : {&clf, &clfWeak}) {
        RowVector4 dhdx;
        double dhdu = 0.0;
        const double h = c->clfConstraint(x, u, 0.1, dhdx, dhdu);
        EXPECT_NEAR(h, c->clfConstraint(x, u, 0.1), 1e-12);
        for (int i = 0; i < 4; ++i) {
          Vector4 xp = x, xm = x;
          xp[i] += eps;
          xm[i] -= eps;
          const double dh =
              (c->clfConstraint(xp, u, 0.1) - c->clfConstraint(xm, u, 0.1)) / (2 * eps);
          EXPECT_NEAR(dh, dhdx[i], 1e-5 * (1.0 + std::abs(dh))) << "state " << i;
        }
        const double dhU =
            (c->clfConstraint(x, u + eps, 0.1) - c->clfConstraint(x, u - eps, 0.1)) / (2 * eps);
        EXPECT_NEAR(dhU, dhdu, 1e-6 * (1.0 + std::abs(dhU)));
      }
      for (int i = 0; i < 4; ++i) {
        Vector4 xp = x, xm = x;
        xp[i] += eps;
        xm[i] -= eps;
        const Vector4 col = (eulerStep(p, xp, u, dt) - eulerStep(p, xm, u, dt)) / (2 * eps);
        EXPECT_LT((col - A.col(i)).norm(), 1e-7) << "state " << i;
      }
      const Vector4 colU =
          (eulerStep(p, x, u + eps, dt) - eulerStep(p, x, u - eps, dt)) / (2 * eps);
      EXPECT_LT((colU - B).norm(), 1e-9);
    }
  }
}
