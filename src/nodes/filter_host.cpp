#include "wheelchair_localization/ros/filter_host.h"

int main(int argc, char** argv)
{
  return wheelchair_localization::ros_interface::runFilterHost(argc, argv);
}
