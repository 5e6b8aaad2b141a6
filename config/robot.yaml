# ANYmal C robot description and canonical conventions, read by pmpc_model's
# loadRobotDescription() (include/perceptive_mpc/model/robot_description.h); every key required.
#
# urdf: path of the URDF; "default" means the copy scripts/setup.sh fetched from
# example-robot-data 6.0.0 (robots/anymal_c_simple_description/urdf/anymal.urdf).
urdf: default

# Canonical leg order LF, RF, LH, RH; canonical joint order per leg HAA, HFE, KFE.
joint_names: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE,
              LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE]
foot_frames: [LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT]
knee_frames: [LF_KFE, RF_KFE, LH_KFE, RH_KFE]
hip_frames: [LF_HAA, RF_HAA, LH_HAA, RH_HAA]

# Nominal standing configuration: base height [m] and joint angles [rad] in canonical order.
nominal_base_height: 0.575
nominal_joint_angles: [-0.25, 0.60, -0.85, 0.25, 0.60, -0.85,
                       -0.25, -0.60, 0.85, 0.25, -0.60, 0.85]
