# Contact states of the four feet (order LF, RF, LH, RH), stamped with the sim time they hold at.
std_msgs/Header header               # frame_id: the world frame (odom)
FootContact[] feet
