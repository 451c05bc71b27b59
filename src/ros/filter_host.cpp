#include "wheelchair_localization/ros/filter_host.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "wheelchair_localization/ros/ekf_node.h"
#include "wheelchair_localization/ros/filter_host_parameters.h"
#include "wheelchair_localization/ros/navsat_transform_node.h"
#include "wheelchair_localization/ros/network_thread_clock.h"
#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/shared_by_process.h"

namespace wheelchair_localization
{
namespace ros_interface
{

namespace
{
// One hosted node's handles and parameters, read before anything runs.
struct Hosted
{
  HostedNodeParameters host;
  ros::NodeHandle nh;          // the host's namespace with the node's remappings
  ros::NodeHandle private_nh;  // its name's namespace: its parameters, private services, diagnostics' name
  EkfNodeParameters ekf;
  NavSatParameters navsat;
};

// The host runs every hosted node on its own loop: a hosted node's own event_loop, where set, must agree.
void reportOwnEventLoop(const Hosted& h, EventLoop host_loop)
{
  const EventLoop own = h.host.type == HostedNodeParameters::Type::kEkfNode ? h.ekf.event_loop : h.navsat.event_loop;
  if (own != host_loop && h.private_nh.hasParam("event_loop"))
  {
    ROS_WARN_STREAM("filter_host: " << h.private_nh.getNamespace() << "/event_loop (" << eventLoopName(own)
                                    << ") ignored: the hosted nodes run on filter_host's ~event_loop ("
                                    << eventLoopName(host_loop) << ")");
  }
}
}  // namespace

int runFilterHost(int argc, char** argv)
{
  initRosWithNetworkThreadClock(argc, argv, "filter_host");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::vector<Hosted> hosted;
  std::string current = "filter_host";
  EventLoop event_loop = EventLoop::kNetworkThread;
  try
  {
    event_loop = readEventLoop(RosParameterSource(private_nh), "event_loop", event_loop);
    for (const HostedNodeParameters& node : loadFilterHostParameters(RosParameterSource(private_nh)))
    {
      Hosted h;
      h.host = node;
      h.nh = ros::NodeHandle(nh, "", node.remappings);
      h.private_nh = ros::NodeHandle(h.nh, node.name);
      current = node.name;
      if (node.type == HostedNodeParameters::Type::kEkfNode)
      {
        h.ekf = loadEkfNodeParametersReporting(h.private_nh);
      }
      else
      {
        h.navsat = loadNavSatParametersReporting(h.private_nh);
      }
      reportOwnEventLoop(h, event_loop);
      hosted.push_back(h);
    }
  }
  catch (const ParameterError& error)
  {
    ROS_FATAL_STREAM("filter_host: " << current << ": " << error.what());
    return 2;
  }
  const std::unique_ptr<CycleLoop> loop = makeCycleLoop(event_loop, nh);  // outlives the nodes
  CycleLoop& cycles = *loop;
  TransformBatch transform_batch;
  SharedByProcess shared;
  shared.transforms = std::make_shared<TransformLookup>();
  shared.transform_batch = &transform_batch;
  cycles.setAfterCycles([&transform_batch]() { transform_batch.flush(); });
  std::vector<std::unique_ptr<EkfNode>> ekf_nodes;
  std::vector<std::unique_ptr<NavSatTransformNode>> navsat_nodes;
  try
  {
    for (Hosted& h : hosted)
    {
      current = h.host.name;
      if (h.host.type == HostedNodeParameters::Type::kEkfNode)
      {
        ekf_nodes.emplace_back(new EkfNode(h.nh, h.private_nh, h.ekf, cycles, shared));
      }
      else
      {
        navsat_nodes.emplace_back(new NavSatTransformNode(h.nh, h.private_nh, h.navsat, cycles, shared));
      }
      ROS_INFO_STREAM("filter_host: running " << h.private_nh.getNamespace());
    }
  }
  catch (const std::runtime_error& error)
  {
    ROS_FATAL_STREAM("filter_host: " << current << ": " << error.what());
    return 2;
  }
  ROS_INFO_STREAM("filter_host: event_loop " << eventLoopName(event_loop));
  cycles.spin();
  return 0;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
