// A ROS bag (format 2.0, uncompressed) written in one pass by a process that only appends: ekf_offline's
// outputs, some 70 messages per simulated second.
//
// Why not rosbag::Bag: its writer seeks to the end of the file before every message (a flush, an lseek
// and an fstat each), and constructing one crawls the package path for its encryption plugins: a sixth
// of ekf_offline's CPU on a 150 m run. This writer keeps the chunk being written in memory and writes the
// bytes rosbag::Bag writes for the same calls (a test compares them; src/wheelchair_localization/
// bag_writer.py is the Python twin the simulated runs use, matching rosbag.Bag's), so rosbag, rqt_bag and
// both readers read it as any other bag.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_BAG_WRITER_H
#define WHEELCHAIR_LOCALIZATION_ROS_BAG_WRITER_H

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <ros/time.h>

namespace wheelchair_localization
{
namespace ros_interface
{

class BagWriter
{
public:
  // Opens (truncates) `path`; throws std::runtime_error naming it when it cannot.
  explicit BagWriter(const std::string& path, std::size_t chunk_threshold_bytes = 768 * 1024);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  template <typename Message>
  void write(const std::string& topic, const ros::Time& stamp, const Message& message)
  {
    namespace traits = ros::message_traits;
    const std::uint32_t length = ros::serialization::serializationLength(message);
    std::vector<std::uint8_t>& data =
        beginMessage(topic, traits::DataType<Message>::value(), traits::MD5Sum<Message>::value(),
                     traits::Definition<Message>::value(), stamp, length);
    const std::size_t start = data.size();
    data.resize(start + length);
    ros::serialization::OStream stream(data.data() + start, length);
    ros::serialization::serialize(stream, message);
    endMessage();
  }

  // Writes what is buffered, the index and the file header; throws std::runtime_error on a write error.
  // The destructor closes too, but cannot report a failure.
  void close();

private:
  struct Connection
  {
    std::uint32_t id;
    std::vector<std::uint8_t> record;          // the connection record (header and its data)
    std::vector<std::uint8_t> message_prefix;  // a message record's header up to its time
  };
  struct IndexEntry
  {
    std::uint32_t secs, nsecs, offset;
  };
  struct ChunkInfo
  {
    std::uint64_t position;
    ros::Time start, end;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> counts;  // connection id, messages
  };

  // Appends a message record's header to the chunk (the connection record first, on its first message)
  // and returns the chunk's data, to which the caller appends `length` bytes of the serialized message.
  std::vector<std::uint8_t>& beginMessage(const std::string& topic, const std::string& type, const std::string& md5sum,
                                          const std::string& definition, const ros::Time& stamp, std::uint32_t length);
  void endMessage();
  void writeChunk();
  void writeFileHeader(std::uint64_t index_position);
  void writeBytes(const std::vector<std::uint8_t>& bytes);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::size_t chunk_threshold_bytes_;
  std::uint64_t position_ = 0;
  std::map<std::string, Connection> connections_;
  std::vector<const Connection*> connection_order_;
  std::vector<ChunkInfo> chunks_;
  std::vector<std::uint8_t> chunk_;
  bool chunk_open_ = false;
  ros::Time chunk_start_, chunk_end_;
  // Per connection id (in the order connections first appear in the chunk): its messages in the chunk.
  using ConnectionIndex = std::pair<std::uint32_t, std::vector<IndexEntry>>;
  std::vector<ConnectionIndex> chunk_index_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_BAG_WRITER_H
