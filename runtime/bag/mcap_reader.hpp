// Reads MCAP files (version 1) front to back, as they were written: schemas and
// channels as they come, messages in file order, chunks (zstd or uncompressed)
// unpacked and their CRCs checked. A file whose writer was killed reads up to its last
// complete record; complete() says whether the footer was reached.
#pragma once
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace exg::bag {

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;  // ns since the epoch
  std::string_view data;                    // valid during the callback
};

class McapReader {
 public:
  // @throws std::runtime_error when the file cannot be opened or is not MCAP.
  explicit McapReader(const std::string& path);

  // Calls on_message for every message, in file order, after the schema and channel it
  // refers to are known; stops early when on_message returns false. Reads from the
  // start each time. @throws std::runtime_error on a corrupt record (a CRC mismatch, a
  // message on an unknown channel), naming its offset.
  void read(const std::function<bool(const McapMessage&)>& on_message);

  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  // After read(): whether the footer was reached (false for a file whose writer was
  // killed), the chunks seen and their compressions.
  bool complete() const { return complete_; }
  std::size_t chunks() const { return chunks_; }
  const std::map<std::string, std::size_t>& compressions() const { return compressions_; }
  std::string profile() const { return profile_; }
  uint64_t file_size() const { return file_size_; }

 private:
  // One record's content; false at the end of the data or at a truncated record.
  bool next(std::string& content, uint8_t& op);
  // Handles one record; false to stop.
  bool handle(uint8_t op, std::string_view content, uint64_t offset,
              const std::function<bool(const McapMessage&)>& on_message);

  std::string path_;
  std::ifstream in_;
  uint64_t file_size_ = 0;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  bool complete_ = false;
  std::size_t chunks_ = 0;
  std::map<std::string, std::size_t> compressions_;
  std::string profile_;
};

}  // namespace exg::bag
