#include "runtime/bag/mcap_reader.hpp"

#include <filesystem>
#include <stdexcept>

#include <zlib.h>
#include <zstd.h>

#include "runtime/bag/mcap_format.hpp"

namespace exg::bag {

using mcap::Cursor;
using mcap::Op;

McapReader::McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error("cannot open '" + path + "'");
  file_size_ = std::filesystem::file_size(path);
  std::string magic(mcap::kMagic.size(), '\0');
  if (!in_.read(magic.data(), magic.size()) || magic != mcap::kMagic)
    throw std::runtime_error("'" + path + "' is not an MCAP file (its first bytes are not MCAP's magic)");
}

bool McapReader::next(std::string& content, uint8_t& op) {
  char head[9];
  if (!in_.read(head, sizeof head)) return false;
  uint64_t length = 0;
  op = static_cast<uint8_t>(head[0]);
  std::memcpy(&length, head + 1, 8);
  const uint64_t at = static_cast<uint64_t>(in_.tellg());
  if (length > file_size_ - at) return false;  // truncated: the writer was killed in this record
  content.resize(length);
  return static_cast<bool>(in_.read(content.data(), static_cast<std::streamsize>(length)));
}

void McapReader::read(const std::function<bool(const McapMessage&)>& on_message) {
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(mcap::kMagic.size()));
  schemas_.clear();
  channels_.clear();
  compressions_.clear();
  chunks_ = 0;
  complete_ = false;
  std::string content;
  uint8_t op = 0;
  while (true) {
    const uint64_t offset = static_cast<uint64_t>(in_.tellg());
    if (!next(content, op)) return;
    if (!handle(op, content, offset, on_message)) return;
    if (op == static_cast<uint8_t>(Op::Footer)) {
      complete_ = true;
      return;
    }
  }
}

bool McapReader::handle(uint8_t op, std::string_view content, uint64_t offset,
                        const std::function<bool(const McapMessage&)>& on_message) {
  const auto where = [&] { return "'" + path_ + "' at byte " + std::to_string(offset) + ": "; };
  try {
    Cursor c(content);
    switch (static_cast<Op>(op)) {
      case Op::Header:
        profile_ = std::string(c.str());
        break;
      case Op::Schema: {
        McapSchema s;
        s.id = c.u16();
        s.name = c.str();
        s.encoding = c.str();
        s.data = c.str();
        schemas_[s.id] = std::move(s);
        break;
      }
      case Op::Channel: {
        McapChannel ch;
        ch.id = c.u16();
        ch.schema_id = c.u16();
        ch.topic = c.str();
        ch.message_encoding = c.str();
        ch.metadata = c.string_map();
        channels_[ch.id] = std::move(ch);
        break;
      }
      case Op::Message: {
        McapMessage m;
        m.channel_id = c.u16();
        m.sequence = c.u32();
        m.log_time = c.u64();
        m.publish_time = c.u64();
        m.data = c.rest();
        if (!channels_.count(m.channel_id))
          throw mcap::FormatError("a message on channel " + std::to_string(m.channel_id) + ", which was never defined");
        return on_message(m);
      }
      case Op::Chunk: {
        c.u64();  // message start and end times
        c.u64();
        const uint64_t size = c.u64();
        const uint32_t crc = c.u32();
        const std::string compression(c.str());
        const std::string_view packed = c.take(c.u64());
        std::string records;
        if (compression == "zstd") {
          // The size the chunk claims must be the frame's, before anything is allocated for it.
          if (ZSTD_getFrameContentSize(packed.data(), packed.size()) != size)
            throw mcap::FormatError("a zstd chunk whose size is not its frame's");
          records.resize(size);
          const std::size_t n = ZSTD_decompress(records.data(), records.size(), packed.data(), packed.size());
          if (ZSTD_isError(n) || n != size) throw mcap::FormatError("a zstd chunk that does not decompress");
        } else if (compression.empty()) {
          if (packed.size() != size) throw mcap::FormatError("an uncompressed chunk whose size is not its records'");
          records = packed;
        } else {
          throw mcap::FormatError("a chunk compressed with '" + compression + "' (only zstd and none are read)");
        }
        if (crc != 0 && crc != ::crc32(0, reinterpret_cast<const Bytef*>(records.data()), static_cast<uInt>(records.size())))
          throw mcap::FormatError("a chunk whose CRC does not match its records");
        ++chunks_;
        ++compressions_[compression.empty() ? "none" : compression];
        Cursor inner(records);
        while (!inner.done()) {
          const uint8_t inner_op = inner.u8();
          const std::string_view inner_content = inner.take(inner.u64());
          if (!handle(inner_op, inner_content, offset, on_message)) return false;
        }
        break;
      }
      default:
        break;  // indexes, statistics, attachments, metadata: not needed to read front to back
    }
  } catch (const mcap::FormatError& e) {
    // The file's fault, said with where it is; what on_message throws passes untouched.
    throw std::runtime_error(where() + e.what());
  }
  return true;
}

}  // namespace exg::bag
