# One MPC plan (pmpc_locomotion LocomotionMpc policy + foot references of the same update).
# State and input layout of pmpc_locomotion SwitchedModelState (thesis order): x (48) = base ZYX
# Euler angles, base position (world), base angular and linear velocity (base frame), joint
# angles, loopshaping filter states (forces, joint velocities); nu (24) = filter inputs.
std_msgs/Header header               # frame_id: world frame; stamp: plan start (sim time)
float64[] times                      # [s] relative to header.stamp, one per node
uint32 state_dim                     # 48
float64[] states                     # row-major, times.size() x state_dim
uint32 input_dim                     # 24
float64[] inputs                     # row-major, times.size() x input_dim
int32[] modes                        # contact mode per node (bit l set = leg l in contact)
PlannedFoothold[] footholds          # stance phases in the horizon, per leg in time order
