#include "wheelchair_localization/ros/bag_writer.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

using Bytes = std::vector<std::uint8_t>;
using Fields = std::vector<std::pair<std::string, Bytes>>;

constexpr std::uint8_t kOpMessageData = 2;
constexpr std::uint8_t kOpFileHeader = 3;
constexpr std::uint8_t kOpIndexData = 4;
constexpr std::uint8_t kOpChunk = 5;
constexpr std::uint8_t kOpChunkInfo = 6;
constexpr std::uint8_t kOpConnection = 7;
constexpr std::uint32_t kIndexVersion = 1;
constexpr std::uint32_t kChunkInfoVersion = 1;
constexpr std::size_t kFileHeaderLength = 4096;  // the file header record is padded to this, rewritten last
const std::string kVersionLine = "#ROSBAG V2.0\n";

void appendUint32(Bytes& out, std::uint32_t value)
{
  for (int i = 0; i < 4; ++i)
  {
    out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
}

Bytes uint32Bytes(std::uint32_t value)
{
  Bytes out;
  appendUint32(out, value);
  return out;
}

Bytes uint64Bytes(std::uint64_t value)
{
  Bytes out;
  appendUint32(out, static_cast<std::uint32_t>(value));
  appendUint32(out, static_cast<std::uint32_t>(value >> 32));
  return out;
}

Bytes timeBytes(const ros::Time& time)
{
  Bytes out;
  appendUint32(out, time.sec);
  appendUint32(out, time.nsec);
  return out;
}

Bytes textBytes(const std::string& text)
{
  return Bytes(text.begin(), text.end());
}

// A record header: its length, then each name=value with its own length, in name order (as rosbag's
// C++ writer, whose headers are maps, has them).
Bytes header(Fields fields)
{
  std::sort(fields.begin(), fields.end(),
            [](const Fields::value_type& a, const Fields::value_type& b) { return a.first < b.first; });
  Bytes body;
  for (const auto& field : fields)
  {
    appendUint32(body, static_cast<std::uint32_t>(field.first.size() + 1 + field.second.size()));
    body.insert(body.end(), field.first.begin(), field.first.end());
    body.push_back('=');
    body.insert(body.end(), field.second.begin(), field.second.end());
  }
  Bytes out = uint32Bytes(static_cast<std::uint32_t>(body.size()));
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

Bytes record(const Fields& fields, const Bytes& data)
{
  Bytes out = header(fields);
  appendUint32(out, static_cast<std::uint32_t>(data.size()));
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

}  // namespace

BagWriter::BagWriter(const std::string& path, std::size_t chunk_threshold_bytes)
  : path_(path)
  , chunk_threshold_bytes_(chunk_threshold_bytes)
{
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr)
  {
    throw std::runtime_error("cannot write the bag " + path);
  }
  writeBytes(Bytes(kVersionLine.begin(), kVersionLine.end()));
  writeFileHeader(0);
}

BagWriter::~BagWriter()
{
  try
  {
    close();
  }
  catch (const std::exception&)
  {
    // The destructor cannot report it; close() called by the owner does.
  }
}

std::vector<std::uint8_t>& BagWriter::beginMessage(const std::string& topic, const std::string& type,
                                                   const std::string& md5sum, const std::string& definition,
                                                   const ros::Time& stamp, std::uint32_t length)
{
  if (!chunk_open_)
  {
    chunk_open_ = true;
    chunk_start_ = chunk_end_ = stamp;
  }
  auto found = connections_.find(topic);
  if (found == connections_.end())
  {
    Connection connection;
    connection.id = static_cast<std::uint32_t>(connections_.size());
    connection.record =
        header({ { "op", { kOpConnection } }, { "topic", textBytes(topic) }, { "conn", uint32Bytes(connection.id) } });
    const Bytes data = header({ { "type", textBytes(type) },
                                { "md5sum", textBytes(md5sum) },
                                { "message_definition", textBytes(definition) } });
    connection.record.insert(connection.record.end(), data.begin(), data.end());
    // A message record's header up to its time (its last field in name order), the same for every message
    // of the topic.
    connection.message_prefix = header(
        { { "op", { kOpMessageData } }, { "conn", uint32Bytes(connection.id) }, { "time", timeBytes(ros::Time()) } });
    connection.message_prefix.resize(connection.message_prefix.size() - 8);
    found = connections_.emplace(topic, std::move(connection)).first;
    connection_order_.push_back(&found->second);
    chunk_.insert(chunk_.end(), found->second.record.begin(), found->second.record.end());
  }
  const std::uint32_t id = found->second.id;
  auto entries =
      std::find_if(chunk_index_.begin(), chunk_index_.end(), [id](const ConnectionIndex& e) { return e.first == id; });
  if (entries == chunk_index_.end())
  {
    chunk_index_.emplace_back(id, std::vector<IndexEntry>());
    entries = chunk_index_.end() - 1;
  }
  entries->second.push_back({ stamp.sec, stamp.nsec, static_cast<std::uint32_t>(chunk_.size()) });
  chunk_start_ = std::min(chunk_start_, stamp);
  chunk_end_ = std::max(chunk_end_, stamp);
  const Bytes& prefix = found->second.message_prefix;
  chunk_.insert(chunk_.end(), prefix.begin(), prefix.end());
  appendUint32(chunk_, stamp.sec);
  appendUint32(chunk_, stamp.nsec);
  appendUint32(chunk_, length);
  return chunk_;
}

void BagWriter::endMessage()
{
  if (chunk_.size() > chunk_threshold_bytes_)
  {
    writeChunk();
  }
}

void BagWriter::writeChunk()
{
  ChunkInfo info;
  info.position = position_;
  info.start = chunk_start_;
  info.end = chunk_end_;
  const std::uint32_t size = static_cast<std::uint32_t>(chunk_.size());
  Bytes out = header({ { "op", { kOpChunk } }, { "compression", textBytes("none") }, { "size", uint32Bytes(size) } });
  appendUint32(out, size);
  writeBytes(out);
  writeBytes(chunk_);
  std::sort(chunk_index_.begin(), chunk_index_.end(),  // in connection order, as rosbag has them
            [](const ConnectionIndex& a, const ConnectionIndex& b) { return a.first < b.first; });
  for (auto& entries : chunk_index_)
  {
    // A back-dated stamp goes before the later ones already written, after any equal (as rosbag sorts).
    std::stable_sort(entries.second.begin(), entries.second.end(), [](const IndexEntry& a, const IndexEntry& b) {
      return a.secs < b.secs || (a.secs == b.secs && a.nsecs < b.nsecs);
    });
    Bytes index;
    for (const IndexEntry& entry : entries.second)
    {
      appendUint32(index, entry.secs);
      appendUint32(index, entry.nsecs);
      appendUint32(index, entry.offset);
    }
    writeBytes(record({ { "op", { kOpIndexData } },
                        { "conn", uint32Bytes(entries.first) },
                        { "ver", uint32Bytes(kIndexVersion) },
                        { "count", uint32Bytes(static_cast<std::uint32_t>(entries.second.size())) } },
                      index));
    info.counts.emplace_back(entries.first, static_cast<std::uint32_t>(entries.second.size()));
  }
  chunks_.push_back(std::move(info));
  chunk_.clear();
  chunk_index_.clear();
  chunk_open_ = false;
}

void BagWriter::close()
{
  if (file_ == nullptr)
  {
    return;
  }
  if (chunk_open_)
  {
    writeChunk();
  }
  const std::uint64_t index_position = position_;
  for (const Connection* connection : connection_order_)
  {
    writeBytes(connection->record);
  }
  for (const ChunkInfo& chunk : chunks_)
  {
    Bytes counts;
    for (const auto& count : chunk.counts)
    {
      appendUint32(counts, count.first);
      appendUint32(counts, count.second);
    }
    writeBytes(record({ { "op", { kOpChunkInfo } },
                        { "ver", uint32Bytes(kChunkInfoVersion) },
                        { "chunk_pos", uint64Bytes(chunk.position) },
                        { "start_time", timeBytes(chunk.start) },
                        { "end_time", timeBytes(chunk.end) },
                        { "count", uint32Bytes(static_cast<std::uint32_t>(chunk.counts.size())) } },
                      counts));
  }
  const bool sought = std::fseek(file_, static_cast<long>(kVersionLine.size()), SEEK_SET) == 0;
  if (sought)
  {
    writeFileHeader(index_position);
  }
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!sought || !closed)
  {
    throw std::runtime_error("cannot finish the bag " + path_);
  }
}

void BagWriter::writeFileHeader(std::uint64_t index_position)
{
  Bytes out = header({ { "op", { kOpFileHeader } },
                       { "index_pos", uint64Bytes(index_position) },
                       { "conn_count", uint32Bytes(static_cast<std::uint32_t>(connections_.size())) },
                       { "chunk_count", uint32Bytes(static_cast<std::uint32_t>(chunks_.size())) } });
  const std::size_t header_length = out.size() - 4;
  const std::size_t padding = header_length < kFileHeaderLength ? kFileHeaderLength - header_length : 0;
  appendUint32(out, static_cast<std::uint32_t>(padding));
  out.insert(out.end(), padding, ' ');
  writeBytes(out);
}

void BagWriter::writeBytes(const std::vector<std::uint8_t>& bytes)
{
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
  {
    throw std::runtime_error("cannot write the bag " + path_);
  }
  position_ += bytes.size();
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
