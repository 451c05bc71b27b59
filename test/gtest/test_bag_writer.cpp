// BagWriter's bags: the bytes rosbag::Bag writes for the same calls, and read back through rosbag's own
// reader (topics, types, stamps, contents, a back-dated stamp's order, several chunks).
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/NavSatFix.h>
#include <unistd.h>

#include "wheelchair_localization/ros/bag_writer.h"

using wheelchair_localization::ros_interface::BagWriter;

namespace
{

std::string temporaryPath()
{
  char path[] = "/tmp/test_bag_writer_XXXXXX";
  const int descriptor = mkstemp(path);
  if (descriptor >= 0)
  {
    close(descriptor);
  }
  return path;
}

nav_msgs::Odometry odometry(double x)
{
  nav_msgs::Odometry message;
  message.header.frame_id = "odom";
  message.child_frame_id = "base_link";
  message.pose.pose.position.x = x;
  message.pose.covariance[35] = 0.25 * x;
  return message;
}

}  // namespace

TEST(BagWriter, RosbagReadsBackWhatItWrote)
{
  const std::string path = temporaryPath();
  {
    BagWriter writer(path, 2048);  // a small threshold: several chunks
    for (int i = 0; i < 200; ++i)
    {
      writer.write("/odometry/filtered", ros::Time(100, 10000000 * i), odometry(i));
      if (i % 50 == 0)
      {
        sensor_msgs::NavSatFix fix;
        fix.latitude = -27.5 + 1e-6 * i;
        writer.write("/gps/filtered", ros::Time(100, 10000000 * i), fix);
      }
    }
    writer.close();
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View odometry_view(bag, rosbag::TopicQuery("/odometry/filtered"));
  ASSERT_EQ(odometry_view.size(), 200u);
  int i = 0;
  for (const rosbag::MessageInstance& instance : odometry_view)
  {
    const nav_msgs::Odometry::ConstPtr message = instance.instantiate<nav_msgs::Odometry>();
    ASSERT_TRUE(message != nullptr);
    EXPECT_EQ(instance.getTime(), ros::Time(100, 10000000 * i));
    EXPECT_EQ(instance.getDataType(), "nav_msgs/Odometry");
    EXPECT_EQ(instance.getMD5Sum(), ros::message_traits::MD5Sum<nav_msgs::Odometry>::value());
    EXPECT_EQ(message->child_frame_id, "base_link");
    EXPECT_DOUBLE_EQ(message->pose.pose.position.x, i);
    EXPECT_DOUBLE_EQ(message->pose.covariance[35], 0.25 * i);
    ++i;
  }
  rosbag::View fix_view(bag, rosbag::TopicQuery("/gps/filtered"));
  ASSERT_EQ(fix_view.size(), 4u);
  EXPECT_NEAR(fix_view.begin()->instantiate<sensor_msgs::NavSatFix>()->latitude, -27.5, 1e-12);
  bag.close();
  std::remove(path.c_str());
}

TEST(BagWriter, ABackDatedStampIsReadInTimeOrder)
{
  const std::string path = temporaryPath();
  {
    BagWriter writer(path);
    writer.write("/odometry/filtered", ros::Time(10, 0), odometry(1.0));
    writer.write("/odometry/filtered", ros::Time(12, 0), odometry(3.0));
    writer.write("/odometry/filtered", ros::Time(11, 0), odometry(2.0));
    writer.close();
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<double> order;
  for (const rosbag::MessageInstance& instance : rosbag::View(bag))
  {
    order.push_back(instance.instantiate<nav_msgs::Odometry>()->pose.pose.position.x);
  }
  EXPECT_EQ(order, (std::vector<double>{ 1.0, 2.0, 3.0 }));
  bag.close();
  std::remove(path.c_str());
}

TEST(BagWriter, AnEmptyBagIsABag)
{
  const std::string path = temporaryPath();
  BagWriter(path).close();
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag).size(), 0u);
  bag.close();
  std::remove(path.c_str());
}

TEST(BagWriter, AFolderThatIsNotThereIsAnError)
{
  EXPECT_THROW(BagWriter("/nonexistent_folder_of_the_test/out.bag"), std::runtime_error);
}

TEST(BagWriter, WritesTheBytesRosbagWrites)
{
  const std::string ours = temporaryPath();
  const std::string theirs = temporaryPath();
  {
    BagWriter writer(ours, 4096);
    rosbag::Bag bag(theirs, rosbag::bagmode::Write);
    bag.setChunkThreshold(4096);
    for (int i = 0; i < 100; ++i)
    {
      const ros::Time stamp(50, 20000000 * i);
      writer.write("/odometry/filtered", stamp, odometry(i));
      bag.write("/odometry/filtered", stamp, odometry(i));
      if (i % 30 == 0)
      {
        sensor_msgs::NavSatFix fix;
        writer.write("/gps/filtered", stamp, fix);
        bag.write("/gps/filtered", stamp, fix);
      }
    }
    writer.close();
    bag.close();
  }
  auto read = [](const std::string& path) {
    std::vector<char> bytes;
    std::FILE* file = std::fopen(path.c_str(), "rb");
    for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file))
    {
      bytes.push_back(static_cast<char>(c));
    }
    std::fclose(file);
    return bytes;
  };
  const std::vector<char> our_bytes = read(ours), their_bytes = read(theirs);
  EXPECT_EQ(our_bytes.size(), their_bytes.size());
  EXPECT_TRUE(our_bytes == their_bytes);
  std::remove(ours.c_str());
  std::remove(theirs.c_str());
}
