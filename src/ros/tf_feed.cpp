#include "tf_feed.h"

#include <ros/transport_hints.h>

namespace pmpc::ros_layer {

TfFeed::TfFeed(tf2::BufferCore& buffer, std::uint32_t queueSize, bool spinThread,
               const std::string& tfTopic, const std::string& staticTopic)
    : buffer_(buffer) {
  nh_.setCallbackQueue(&queue_);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  tfSub_ = nh_.subscribe<tf2_msgs::TFMessage>(
      tfTopic, queueSize,
      [this](const ros::MessageEvent<const tf2_msgs::TFMessage>& e) { onMessage(e, false); },
      ros::VoidConstPtr(), hints);
  staticSub_ = nh_.subscribe<tf2_msgs::TFMessage>(
      staticTopic, queueSize,
      [this](const ros::MessageEvent<const tf2_msgs::TFMessage>& e) { onMessage(e, true); },
      ros::VoidConstPtr(), hints);
  if (spinThread) {
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
  }
}

TfFeed::~TfFeed() {
  if (spinner_) {
    spinner_->stop();
  }
  tfSub_.shutdown();
  staticSub_.shutdown();
}

void TfFeed::callAvailable() {
  queue_.callAvailable();
}

void TfFeed::onMessage(const ros::MessageEvent<const tf2_msgs::TFMessage>& event, bool isStatic) {
  const std::string& authority = event.getPublisherName();
  for (const geometry_msgs::TransformStamped& transform : event.getMessage()->transforms) {
    if (!buffer_.setTransform(transform, authority, isStatic)) {
      ++rejected_;
    }
  }
}

}  // namespace pmpc::ros_layer
