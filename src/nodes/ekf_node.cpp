#include "wheelchair_localization/ros/ekf_node.h"

int main(int argc, char** argv)
{
  return wheelchair_localization::ros_interface::runEkfNode(argc, argv);
}
