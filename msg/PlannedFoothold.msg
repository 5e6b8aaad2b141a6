# One planned stance phase of one foot (pmpc_locomotion FootPhase, section 6.4.5) with its convex
# foothold region (6.21). Times relative to the plan's header.stamp.
uint8 leg                            # 0..3 = LF, RF, LH, RH
float64 start                        # [s] touch-down (or plan start if already in stance)
float64 end                          # [s] lift-off (or end of the horizon)
geometry_msgs/Point position         # foothold, header frame [m]
geometry_msgs/Vector3 normal         # terrain normal at the foothold, unit
int32 region                         # index into the SegmentedTerrain regions, -1: none (flat)
geometry_msgs/Point[] polygon        # convex region vertices (counter-clockwise), header frame;
                                     # empty without segmented terrain
