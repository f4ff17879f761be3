// Writes MCAP files (version 1) as Foxglove and rosbag2 read them: messages in
// zstd-compressed chunks, each followed by its message indexes, and a summary section
// (schemas, channels, statistics, chunk indexes, summary offsets) so readers can seek.
// Every chunk goes to the file when it closes, so a writer killed mid-run leaves a file
// readable up to its last complete chunk; close() (or the destructor) adds the summary.
#pragma once
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace exg::bag {

struct McapWriterOptions {
  std::size_t chunk_size = 4 << 20;  // uncompressed bytes a chunk collects before it is written
  std::string compression = "zstd";  // "zstd" or "" (none)
  int zstd_level = 3;                // zstd's default: fast, about 4:1 on clouds
  std::string profile;               // the Header's profile ("" for none; "ros2" is rosbag2's)
  std::string library = "exgrasp";
};

class McapWriter {
 public:
  // @throws std::runtime_error when the file cannot be created.
  McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();  // close()
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1 (0 means "no schema" to readers). Written at once, outside any
  // chunk, so they precede the messages that use them.
  uint16_t add_schema(const std::string& name, const std::string& encoding, std::string_view data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  // Times in nanoseconds since the epoch.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
             std::string_view data);
  // Writes the open chunk (if any) to the file now.
  void flush();
  // Writes the summary and footer and closes the file; further calls do nothing. After a
  // failed write it only closes the file (which then reads up to its last good chunk).
  void close();

  // Bytes in the file so far, the open chunk's included (uncompressed).
  uint64_t size() const { return offset_ + chunk_.size(); }
  uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length, compressed_size, uncompressed_size;
  };
  void put(std::string_view bytes);
  void record(uint8_t op, std::string_view content, std::string* into = nullptr);

  void check_open() const;
  void write_summary();

  std::FILE* file_ = nullptr;
  bool failed_ = false;  // a write failed: the file is abandoned, nothing more goes in
  McapWriterOptions options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::map<uint16_t, std::string> schemas_, channels_;  // id -> record content, for the summary
  std::string chunk_;                                    // the open chunk's records
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<uint16_t, uint64_t> channel_counts_;
  uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace exg::bag
