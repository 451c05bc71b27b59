// filter_host: ekf_node and navsat_transform_node instances in one process
// (robot_localization ships its nodes as nodelets for the same reason).
//
// Separate processes each receive every sensor message (the IMU at 100 Hz goes
// to both filters and to navsat), wake for their own cycles, and send each other
// their outputs (odometry, /tf) over sockets; each also keeps roscpp's own
// threads, which wake ten times a second. Here one network thread reads each
// sensor message once for all of them, their cycles share wake-ups
// (NetworkThreadCycles), their outputs to each other go through roscpp's
// intraprocess links, and they share one tf buffer: a filter's own transform
// is in it for the nodes after it in ~nodes at the same cycle.
//
// Each hosted node is the node it would be on its own: its parameters from its
// name's namespace, its topics and services under the host's namespace with
// its remappings, its diagnostics under its own name.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_H
#define WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_H

namespace wheelchair_localization
{
namespace ros_interface
{

// init, load and validate every hosted node's parameters (a bad one ends the process with exit code 2,
// naming the node and the parameter), run them until shutdown.
int runFilterHost(int argc, char** argv);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_H
