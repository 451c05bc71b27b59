#include "wheelchair_localization/ros/navsat_transform_node.h"

int main(int argc, char** argv)
{
  return wheelchair_localization::ros_interface::runNavSatTransformNode(argc, argv);
}
