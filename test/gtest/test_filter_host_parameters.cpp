// filter_host's ~nodes without a master: the list as a launch file writes it, and every malformed
// entry stopped with a message naming the parameter and what is accepted.
#include <gtest/gtest.h>

#include <string>

#include "wheelchair_localization/ros/filter_host_parameters.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/yaml_parameters.h"

namespace wl = wheelchair_localization::ros_interface;
using Type = wl::HostedNodeParameters::Type;

namespace
{

std::vector<wl::HostedNodeParameters> load(const std::string& yaml)
{
  return wl::loadFilterHostParameters(wl::TreeParameterSource(wl::parseYamlParameters(yaml)));
}

// The message of the ParameterError the YAML gives ("" when it loads).
std::string problem(const std::string& yaml)
{
  try
  {
    load(yaml);
  }
  catch (const wl::ParameterError& error)
  {
    EXPECT_EQ(error.name(), "nodes");
    return error.what();
  }
  return "";
}

}  // namespace

TEST(FilterHostParameters, ReadsTheOutdoorLaunchFilesList)
{
  const auto nodes = load(
      "nodes:\n"
      "  - {type: ekf_node, name: ekf_odom}\n"
      "  - {type: ekf_node, name: ekf_map,\n"
      "     remap: [\"odometry/filtered:=odometry/filtered_map\", \"gps/vel:=vel\"]}\n"
      "  - {type: navsat_transform_node, name: navsat_transform, remap: [\"gps/fix:=fix\"]}\n");
  ASSERT_EQ(nodes.size(), 3u);
  EXPECT_EQ(nodes[0].type, Type::kEkfNode);
  EXPECT_EQ(nodes[0].name, "ekf_odom");
  EXPECT_TRUE(nodes[0].remappings.empty());
  EXPECT_EQ(nodes[1].name, "ekf_map");
  ASSERT_EQ(nodes[1].remappings.size(), 2u);
  EXPECT_EQ(nodes[1].remappings.at("odometry/filtered"), "odometry/filtered_map");
  EXPECT_EQ(nodes[1].remappings.at("gps/vel"), "vel");
  EXPECT_EQ(nodes[2].type, Type::kNavSatTransformNode);
  EXPECT_EQ(nodes[2].remappings.at("gps/fix"), "fix");
}

TEST(FilterHostParameters, RejectsAMissingOrEmptyList)
{
  EXPECT_NE(problem("other: 1\n").find("must be a non-empty list"), std::string::npos);
  EXPECT_NE(problem("nodes: []\n").find("must be a non-empty list"), std::string::npos);
  EXPECT_NE(problem("nodes: ekf_odom\n").find("must be a non-empty list"), std::string::npos);
  EXPECT_NE(problem("nodes: [ekf_odom]\n").find("entry 0 must be a struct"), std::string::npos);
}

TEST(FilterHostParameters, RejectsUnknownTypesAndKeys)
{
  EXPECT_NE(problem("nodes: [{type: ukf_node, name: a}]\n").find("type 'ukf_node' is not ekf_node"), std::string::npos);
  EXPECT_NE(problem("nodes: [{name: a}]\n").find("needs a string 'type'"), std::string::npos);
  EXPECT_NE(problem("nodes: [{type: ekf_node, name: a, remaps: []}]\n").find("unknown key 'remaps'"),
            std::string::npos);
}

TEST(FilterHostParameters, RejectsBadAndRepeatedNames)
{
  EXPECT_NE(problem("nodes: [{type: ekf_node}]\n").find("needs a string 'name'"), std::string::npos);
  for (const char* name : { "/ekf_odom", "~ekf", "1ekf", "ekf odom", "\"\"" })
  {
    EXPECT_NE(problem(std::string("nodes: [{type: ekf_node, name: ") + name + "}]\n")
                  .find("must be a valid relative ROS name"),
              std::string::npos)
        << name;
  }
  EXPECT_NE(problem("nodes: [{type: ekf_node, name: a}, {type: navsat_transform_node, name: a}]\n")
                .find("entry 1: name 'a' is used twice"),
            std::string::npos);
}

TEST(FilterHostParameters, RejectsMalformedRemappings)
{
  for (const char* remap : { "[\"odometry/filtered\"]", "[\":=b\"]", "[\"a:=\"]", "[\"a b:=c\"]", "[3]", "a:=b" })
  {
    EXPECT_NE(problem(std::string("nodes: [{type: ekf_node, name: a, remap: ") + remap + "}]\n").find("remap"),
              std::string::npos)
        << remap;
  }
  EXPECT_EQ(problem("nodes: [{type: ekf_node, name: a, remap: [\"a:=/b/c\", \"~x:=y\"]}]\n"), "");
}
