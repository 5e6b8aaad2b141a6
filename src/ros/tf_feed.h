#pragma once
// /tf and /tf_static into a tf2 buffer, as tf2_ros::TransformListener does, but with a queue
// large enough to hold every transform of a long stall: a lost sample is not an error for tf2, it
// interpolates between the neighbours instead, so a node under load (or a bag played in bursts)
// looked up a slightly different pose than the run it replays (replay_roundtrip: elevation -1e-6
// vs -0 from 1.70 s on). The listener's queue of 100 messages is 0.06 s of the sim's and
// robot_state_publisher's 400 Hz transforms.

#include <cstdint>
#include <memory>
#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/spinner.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

namespace pmpc::ros_layer {

class TfFeed {
 public:
  /// Subscribes /tf and /tf_static (or the given topics) with `queueSize` messages each on a
  /// callback queue of its own; `spinThread`: served by a thread of its own (false: by
  /// callAvailable(), for tests).
  TfFeed(tf2::BufferCore& buffer, std::uint32_t queueSize, bool spinThread = true,
         const std::string& tfTopic = "/tf", const std::string& staticTopic = "/tf_static");
  ~TfFeed();
  TfFeed(const TfFeed&) = delete;
  TfFeed& operator=(const TfFeed&) = delete;

  /// Feeds every queued message into the buffer (only without the spin thread).
  void callAvailable();
  /// Transforms the buffer rejected (tf2 logs why: old data, bad quaternion, ...).
  long rejected() const { return rejected_; }

 private:
  void onMessage(const ros::MessageEvent<const tf2_msgs::TFMessage>& event, bool isStatic);

  tf2::BufferCore& buffer_;
  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  ros::Subscriber tfSub_, staticSub_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  long rejected_ = 0;
};

}  // namespace pmpc::ros_layer
