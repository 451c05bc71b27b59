// The start-up half of network_thread_clock.h: which arguments become
// remappings, and when roscpp's own /clock subscription is pointed away.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "wheelchair_localization/ros/network_thread_clock.h"

namespace
{

using wheelchair_localization::ros_interface::addNetworkThreadClockRemapping;
using wheelchair_localization::ros_interface::kUnreadClockTopic;
using wheelchair_localization::ros_interface::takeRemappingArguments;

// argv as main() gets it, over strings this object owns.
class Arguments
{
public:
  explicit Arguments(std::vector<std::string> arguments) : storage_(std::move(arguments))
  {
    for (std::string& argument : storage_)
    {
      pointers_.push_back(&argument[0]);
    }
    argc = static_cast<int>(pointers_.size());
  }
  char** argv() { return pointers_.data(); }
  std::vector<std::string> remaining() const { return { pointers_.begin(), pointers_.begin() + argc }; }

  int argc = 0;

private:
  std::vector<std::string> storage_;
  std::vector<char*> pointers_;
};

TEST(TakeRemappingArguments, TakesEveryFromToPairOutOfArgvAndKeepsTheRestInOrder)
{
  Arguments arguments({ "ekf_node", "--verbose", "odom:=wheel/odom", "__name:=ekf", "_frequency:=50", "extra" });
  const ros::M_string remappings = takeRemappingArguments(arguments.argc, arguments.argv());
  EXPECT_EQ((std::vector<std::string>{ "ekf_node", "--verbose", "extra" }), arguments.remaining());
  ASSERT_EQ(3u, remappings.size());
  EXPECT_EQ("wheel/odom", remappings.at("odom"));
  EXPECT_EQ("ekf", remappings.at("__name"));
  EXPECT_EQ("50", remappings.at("_frequency"));
}

TEST(TakeRemappingArguments, LeavesTheProgramNameAloneEvenIfItLooksLikeARemapping)
{
  Arguments arguments({ "odd:=name", "a:=b" });
  const ros::M_string remappings = takeRemappingArguments(arguments.argc, arguments.argv());
  EXPECT_EQ((std::vector<std::string>{ "odd:=name" }), arguments.remaining());
  EXPECT_EQ(1u, remappings.size());
}

TEST(TakeRemappingArguments, AnEmptyTargetIsStillARemapping)
{
  Arguments arguments({ "node", "topic:=" });
  const ros::M_string remappings = takeRemappingArguments(arguments.argc, arguments.argv());
  EXPECT_EQ(1, arguments.argc);
  EXPECT_EQ("", remappings.at("topic"));
}

TEST(AddNetworkThreadClockRemapping, PointsRoscppsClockAwayWhenTheUserDoesNotRemapIt)
{
  ros::M_string remappings{ { "odom", "wheel/odom" } };
  EXPECT_TRUE(addNetworkThreadClockRemapping(remappings));
  EXPECT_EQ(kUnreadClockTopic, remappings.at("/clock"));
  EXPECT_EQ("wheel/odom", remappings.at("odom"));
}

TEST(AddNetworkThreadClockRemapping, LeavesTheClockToRoscppWhenTheUserRemapsIt)
{
  for (const char* from : { "/clock", "clock" })
  {
    ros::M_string remappings{ { from, "/simulated_clock" } };
    EXPECT_FALSE(addNetworkThreadClockRemapping(remappings)) << from;
    EXPECT_EQ(1u, remappings.size()) << from;
    EXPECT_EQ("/simulated_clock", remappings.at(from)) << from;
  }
}

TEST(AddNetworkThreadClockRemapping, OtherTopicsNamedLikeTheClockDoNotCount)
{
  ros::M_string remappings{ { "~clock", "x" }, { "/sim/clock", "y" }, { "clock_hz", "z" } };
  EXPECT_TRUE(addNetworkThreadClockRemapping(remappings));
  EXPECT_EQ(kUnreadClockTopic, remappings.at("/clock"));
}

}  // namespace
