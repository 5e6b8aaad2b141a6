# Contact state of one foot after the last physics substep (pmpc_sim FootContact).
string name                          # foot frame: LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT
bool in_contact
geometry_msgs/Point position         # foot frame origin, header frame [m]
geometry_msgs/Vector3 force          # force of the terrain on the foot, header frame [N]
float64 sink_depth                   # deepest penetration of the foot sphere [m]
