// What the nodes of one process share when filter_host runs several of them:
// one tf buffer, and one /tf message per wake-up for all their transforms.
// A node alone in its process gets none of it and keeps its own.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_SHARED_BY_PROCESS_H
#define WHEELCHAIR_LOCALIZATION_ROS_SHARED_BY_PROCESS_H

#include <memory>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/transform_broadcaster.h>

#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

// The transforms the nodes broadcast during one wake-up, sent as one /tf message after their cycles
// (NetworkThreadCycles::setAfterCycles): a listener elsewhere gets one message, not one per node.
class TransformBatch
{
public:
  void add(const geometry_msgs::TransformStamped& transform) { transforms_.push_back(transform); }
  void flush()
  {
    if (!transforms_.empty())
    {
      broadcaster_.sendTransform(transforms_);
      transforms_.clear();
    }
  }

private:
  tf2_ros::TransformBroadcaster broadcaster_;
  std::vector<geometry_msgs::TransformStamped> transforms_;
};

struct SharedByProcess
{
  std::shared_ptr<TransformLookup> transforms;  // null: the node's own buffer
  TransformBatch* transform_batch = nullptr;    // null: the node broadcasts each transform at once
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_SHARED_BY_PROCESS_H
