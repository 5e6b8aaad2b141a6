#pragma once

// Templated recursion over one 3-joint leg, in BASE coordinates (internal to pmpc_model).
//
// Working in the base frame (instead of body frames) lets the leg's composite inertia be a plain
// sum and its bias force a plain sum over its bodies, so the leg contributes to eq. (6.7) without
// any force transformation. TQ carries joint-angle derivatives (double or ad::Dual<3>); TV carries
// derivatives w.r.t. (joint angles, joint velocities, base twist) (double or ad::Dual<12>).

#include "perceptive_mpc/model/torso_dynamics.h"
#include "small_linear_algebra.h"

namespace pmpc::model::ad {

template <typename TQ>
struct LegPoses {
  Mat3<TQ> rotation[3];  ///< body k axes in base axes
  Vec3<TQ> origin[3];    ///< body k origin (= joint k position) in base frame
  Vec3<TQ> axis[3];      ///< joint k axis in base axes
  Vec3<TQ> foot;         ///< foot frame origin in base frame
};

template <typename TQ>
void legPoses(const TorsoModel::Leg& leg, const TQ (&q)[3], LegPoses<TQ>& out) {
  using std::cos;
  using std::sin;
  Mat3<TQ> rotation = identityMat<TQ>();
  Vec3<TQ> origin = zeroVec<TQ>();
  for (int k = 0; k < 3; ++k) {
    const TorsoModel::LegBody& body = leg.bodies[static_cast<std::size_t>(k)];
    const Mat3<TQ> jointRotation = rotation * fromEigen(body.jointPlacement.rotation);
    origin = origin + rotation * fromEigen(body.jointPlacement.translation);
    // Rodrigues: Rot(a, q) = 1 + sin q [a]x + (1 - cos q) [a]x^2.
    const Vec3<double> a = fromEigen(body.axis);
    const Mat3<double> K{{{0.0, -a[2], a[1]}, {a[2], 0.0, -a[0]}, {-a[1], a[0], 0.0}}};
    const Mat3<double> K2 = K * K;
    const TQ s = sin(q[k]);
    const TQ oneMinusC = 1.0 - cos(q[k]);
    Mat3<TQ> jointMotion;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        jointMotion(i, j) = s * K(i, j) + oneMinusC * K2(i, j) + (i == j ? 1.0 : 0.0);
      }
    }
    out.axis[k] = jointRotation * a;
    rotation = jointRotation * jointMotion;
    out.rotation[k] = rotation;
    out.origin[k] = origin;
  }
  out.foot = origin + rotation * fromEigen(leg.footPlacement.translation);
}

template <typename TQ, typename TV>
struct LegTerms {
  LegPoses<TQ> poses;
  double mass = 0.0;
  Vec3<TQ> firstMoment;        ///< composite first moment of the leg, base frame
  Mat3<TQ> rotationalInertia;  ///< composite inertia about the base origin, base axes
  Spatial<TV> biasForce;       ///< leg part of n_B without gravity (velocity products)
};

template <typename A, typename B>
Spatial<Product<A, B>> crossMotion(const Spatial<A>& m1, const Spatial<B>& m2) {
  return {cross(m1.angular, m2.linear) + cross(m1.linear, m2.angular),
          cross(m1.angular, m2.angular)};
}

/// Leg contribution to M_B and n_B (gravity excluded; it is exact as g in the base acceleration).
template <typename TQ, typename TV>
void legTerms(const TorsoModel::Leg& leg, const TQ (&q)[3], const TV (&qd)[3],
              const Spatial<TV>& baseTwist, LegTerms<TQ, TV>& out) {
  legPoses(leg, q, out.poses);
  Spatial<TV> twist = baseTwist;
  Spatial<TV> acceleration{zeroVec<TV>(), zeroVec<TV>()};
  out.mass = 0.0;
  out.firstMoment = zeroVec<TQ>();
  out.rotationalInertia = zeroMat<TQ>();
  out.biasForce = {zeroVec<TV>(), zeroVec<TV>()};
  for (int k = 0; k < 3; ++k) {
    const RigidInertia& inertia = leg.bodies[static_cast<std::size_t>(k)].inertia;
    const Mat3<TQ>& R = out.poses.rotation[k];
    const Vec3<TQ>& p = out.poses.origin[k];
    const Vec3<TQ>& z = out.poses.axis[k];
    // Joint motion subspace at the base origin: rotation about z through p.
    const Spatial<TQ> subspace{cross(p, z), z};
    const Spatial<TV> jointTwist{scale(qd[k], subspace.linear), scale(qd[k], subspace.angular)};
    twist = {twist.linear + jointTwist.linear, twist.angular + jointTwist.angular};
    const Spatial<TV> coriolis = crossMotion(twist, jointTwist);
    acceleration = {acceleration.linear + coriolis.linear, acceleration.angular + coriolis.angular};

    // Body inertia in base coordinates (same formula as RigidInertia::expressedIn).
    const double m = inertia.mass;
    const Vec3<TQ> hRotated = R * fromEigen(inertia.firstMoment);
    const Vec3<TQ> h = scale(m, p) + hRotated;
    Mat3<TQ> I = timesTransposed(R * fromEigen(inertia.rotationalInertia), R);
    const TQ diagonal = 2.0 * dot(p, hRotated) + m * dot(p, p);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        I(i, j) = I(i, j) - hRotated[i] * p[j] - p[i] * hRotated[j] - m * p[i] * p[j];
      }
      I(i, i) = I(i, i) + diagonal;
    }
    out.mass += m;
    out.firstMoment = out.firstMoment + h;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        out.rotationalInertia(i, j) = out.rotationalInertia(i, j) + I(i, j);
      }
    }

    // f = I a + v x* (I v)
    const Vec3<TV> momentumLinear = scale(m, twist.linear) + cross(twist.angular, h);
    const Vec3<TV> momentumAngular = I * twist.angular + cross(h, twist.linear);
    const Vec3<TV> forceLinear = scale(m, acceleration.linear) + cross(acceleration.angular, h) +
                                 cross(twist.angular, momentumLinear);
    const Vec3<TV> forceAngular = I * acceleration.angular + cross(h, acceleration.linear) +
                                  cross(twist.angular, momentumAngular) +
                                  cross(twist.linear, momentumLinear);
    out.biasForce = {out.biasForce.linear + forceLinear, out.biasForce.angular + forceAngular};
  }
}

}  // namespace pmpc::model::ad
