#!/usr/bin/env python3
"""Writes test/model/fixtures/anymal_c_pinocchio.json: an independent reference for pmpc_model.

Pinocchio builds the same ANYmal C URDF (free-flyer root, fixed links merged) and evaluates, at
random states with a fixed seed: mass matrix M, nonlinear effects h, gravity vector g, inverse
dynamics tau = RNEA(q, v, a), centre of mass, foot/knee/hip frame positions, world-aligned foot
Jacobians, foot J_dot * v, and the torso dynamics of thesis eq. (6.7) built from M, h and J.
The C++ test (test/model/test_pinocchio_fixtures.cpp) reads the committed JSON; CI never runs
Pinocchio.

Run it in a throwaway virtualenv, never in the system Python:

    python3 -m venv /tmp/pinvenv
    /tmp/pinvenv/bin/pip install pin==3.9.0 cmeel-urdfdom==4.0.1 cmeel-tinyxml2==10.0.0 numpy
    /tmp/pinvenv/bin/python scripts/make_model_fixtures.py --urdf <anymal.urdf>

(pin 3.9.0's wheel is linked against urdfdom 4 and tinyxml2 10; pip would otherwise pick newer
cmeel builds that it cannot load.)

Convention mapping (ours <- Pinocchio), see include/perceptive_mpc/model/state_layout.h:
  q ours = [base position (3), ZYX Euler angles (yaw, pitch, roll), 12 joints canonical]
  q pin  = [base position (3), quaternion (x, y, z, w), 12 joints in Pinocchio's tree order]
  v ours = v pin up to the joint permutation: Pinocchio's free-flyer velocity is already
           [linear; angular] in the LOCAL (base) frame, exactly our convention.
  Canonical joint order: LF, RF, LH, RH x HAA, HFE, KFE. Pinocchio follows urdfdom's
  alphabetical child order (LF, LH, RF, RH), so every joint-indexed row/column is permuted by
  name. Spatial quantities are [linear; angular] in both. Jacobians and J_dot*v are in
  LOCAL_WORLD_ALIGNED (world axes at the frame origin); J_dot*v is the classical acceleration of
  the frame origin at zero v_dot (Pinocchio's getFrameClassicalAcceleration).
  Torso dynamics: contact forces in world axes at the foot frames, disturbance wrench in base
  axes at the base origin, result d/dt of the base-frame twist.
"""

import argparse
import json
import math
import os

import numpy as np
import pinocchio as pin

CANONICAL_JOINTS = [f"{leg}_{joint}" for leg in ("LF", "RF", "LH", "RH")
                    for joint in ("HAA", "HFE", "KFE")]
FEET = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]
KNEES = ["LF_KFE", "RF_KFE", "LH_KFE", "RH_KFE"]
HIPS = ["LF_HAA", "RF_HAA", "LH_HAA", "RH_HAA"]


def rotation_zyx(yaw, pitch, roll):
    cz, sz = math.cos(yaw), math.sin(yaw)
    cy, sy = math.cos(pitch), math.sin(pitch)
    cx, sx = math.cos(roll), math.sin(roll)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx


class Mapping:
    """Index maps between our canonical coordinates and Pinocchio's."""

    def __init__(self, model):
        self.q_index = [model.joints[model.getJointId(n)].idx_q for n in CANONICAL_JOINTS]
        joint_v = [model.joints[model.getJointId(n)].idx_v for n in CANONICAL_JOINTS]
        self.v_perm = list(range(6)) + joint_v  # ours i <- pinocchio v_perm[i]

    def q_to_pin(self, q):
        out = np.zeros(19)
        out[:3] = q[:3]
        quat = pin.Quaternion(rotation_zyx(*q[3:6]))
        out[3:7] = quat.coeffs()  # x, y, z, w
        for j, index in enumerate(self.q_index):
            out[index] = q[6 + j]
        return out

    def v_to_pin(self, v):
        out = np.zeros(18)
        out[self.v_perm] = v
        return out

    def vec_from_pin(self, x):
        return np.asarray(x)[self.v_perm]

    def mat_from_pin(self, m):
        return np.asarray(m)[np.ix_(self.v_perm, self.v_perm)]

    def cols_from_pin(self, m):
        return np.asarray(m)[:, self.v_perm]


def frame_id(model, name):
    return model.getFrameId(name, pin.FrameType.BODY)


def as_list(x):
    return np.asarray(x, dtype=float).tolist()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--urdf", required=True, help="ANYmal C anymal.urdf (example-robot-data 6.0.0)")
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "test",
                                                      "model", "fixtures", "anymal_c_pinocchio.json"))
    parser.add_argument("--states", type=int, default=60)
    parser.add_argument("--seed", type=int, default=20220617)
    args = parser.parse_args()

    model = pin.buildModelFromUrdf(args.urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    mapping = Mapping(model)
    rng = np.random.default_rng(args.seed)

    states = []
    for _ in range(args.states):
        q = np.concatenate([rng.uniform(-2.0, 2.0, 3),
                            [rng.uniform(-math.pi, math.pi), rng.uniform(-1.3, 1.3),
                             rng.uniform(-math.pi, math.pi)],
                            rng.uniform(-2.5, 2.5, 12)])
        v = np.concatenate([rng.normal(0.0, 1.0, 6), rng.normal(0.0, 3.0, 12)])
        a = rng.normal(0.0, 2.0, 18)
        forces = rng.normal(0.0, 80.0, 12)
        forces[2::3] = np.abs(forces[2::3]) + 50.0
        disturbance = rng.normal(0.0, 10.0, 6)

        qp, vp, ap = mapping.q_to_pin(q), mapping.v_to_pin(v), mapping.v_to_pin(a)
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(model, data, qp, vp).copy()
        g = pin.computeGeneralizedGravity(model, data, qp).copy()
        tau = pin.rnea(model, data, qp, vp, ap).copy()
        com = pin.centerOfMass(model, data, qp).copy()

        pin.forwardKinematics(model, data, qp, vp, np.zeros(18))
        pin.computeJointJacobians(model, data, qp)
        pin.updateFramePlacements(model, data)

        def positions(names):
            return [as_list(data.oMf[frame_id(model, n)].translation) for n in names]

        jacobians, jdotv = [], []
        for name in FEET:
            fid = frame_id(model, name)
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            jacobians.append(as_list(mapping.cols_from_pin(J)))
            acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            jdotv.append(as_list(np.concatenate([acc.linear, acc.angular])))

        # Torso dynamics, eq. (6.7) with M_Bj qdd_j = 0, from Pinocchio's M, h and J.
        rhs = disturbance - h[:6]
        for leg, name in enumerate(FEET):
            J = pin.getFrameJacobian(model, data, frame_id(model, name), pin.LOCAL_WORLD_ALIGNED)
            rhs += J[:3, :6].T @ forces[3 * leg:3 * leg + 3]
        base_acc = np.linalg.solve(M[:6, :6], rhs)

        states.append({
            "q": as_list(q), "v": as_list(v), "a": as_list(a),
            "mass_matrix": as_list(mapping.mat_from_pin(M)),
            "nonlinear_effects": as_list(mapping.vec_from_pin(h)),
            "gravity": as_list(mapping.vec_from_pin(g)),
            "rnea": as_list(mapping.vec_from_pin(tau)),
            "center_of_mass": as_list(com),
            "foot_positions": positions(FEET),
            "knee_positions": positions(KNEES),
            "hip_positions": positions(HIPS),
            "foot_jacobians": jacobians,
            "foot_jdot_v": jdotv,
            "contact_forces": as_list(forces),
            "disturbance": as_list(disturbance),
            "torso_acceleration": as_list(base_acc),
        })

    out = {
        "generator": "scripts/make_model_fixtures.py",
        "pinocchio_version": pin.__version__,
        "urdf": "example-robot-data 6.0.0 robots/anymal_c_simple_description/urdf/anymal.urdf",
        "seed": args.seed,
        "joint_names": CANONICAL_JOINTS,
        "foot_frames": FEET, "knee_frames": KNEES, "hip_frames": HIPS,
        "total_mass": pin.computeTotalMass(model),
        "body_count": model.njoints - 1,  # without Pinocchio's "universe"
        "gravity": as_list(model.gravity.linear),
        "states": states,
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as stream:
        json.dump(out, stream, separators=(",", ":"))
        stream.write("\n")
    print(f"wrote {len(states)} states to {os.path.abspath(args.out)}")


if __name__ == "__main__":
    main()
