#include "runtime/bag/mcap_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <zlib.h>
#include <zstd.h>

#include "runtime/bag/mcap_format.hpp"

namespace exg::bag {

using mcap::Builder;
using mcap::Op;

namespace {

uint32_t crc32_of(uint32_t crc, std::string_view bytes) {
  return static_cast<uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string record_bytes(Op op, std::string_view content) {
  Builder b;
  b.u8(static_cast<uint8_t>(op)).u64(content.size()).bytes(content);
  return std::move(b.out);
}

}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options) : options_(std::move(options)) {
  if (options_.compression != "zstd" && !options_.compression.empty())
    throw std::runtime_error("MCAP compression must be zstd or none, not '" + options_.compression + "'");
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
  put(mcap::kMagic);
  Builder header;
  header.str(options_.profile).str(options_.library);
  put(record_bytes(Op::Header, header.out));
  std::fflush(file_);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; close() explicitly to hear why writing failed.
  }
}

void McapWriter::check_open() const {
  if (!file_) throw std::logic_error("McapWriter used after close");
  if (failed_) throw std::runtime_error("the recording cannot be written to any more (an earlier write failed)");
}

void McapWriter::put(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    failed_ = true;
    throw std::runtime_error(std::string("writing the recording failed: ") + std::strerror(errno));
  }
  data_crc_ = crc32_of(data_crc_, bytes);
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, std::string_view data) {
  check_open();
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  Builder b;
  b.u16(id).str(name).str(encoding).str(data);
  put(record_bytes(Op::Schema, b.out));
  schemas_[id] = std::move(b.out);
  return id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  check_open();
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  Builder b;
  b.u16(id).u16(schema_id).str(topic).str(message_encoding).string_map(metadata);
  put(record_bytes(Op::Channel, b.out));
  channels_[id] = std::move(b.out);
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                       std::string_view data) {
  check_open();
  if (!channels_.count(channel_id)) throw std::logic_error("McapWriter::write on unknown channel");
  if (chunk_.empty() || log_time < chunk_start_) chunk_start_ = log_time;
  if (chunk_.empty() || log_time > chunk_end_) chunk_end_ = log_time;
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Builder b;
  b.u8(static_cast<uint8_t>(Op::Message)).u64(2 + 4 + 8 + 8 + data.size());
  b.u16(channel_id).u32(sequence).u64(log_time).u64(publish_time);
  chunk_ += b.out;
  chunk_.append(data);
  if (message_count_ == 0 || log_time < first_time_) first_time_ = log_time;
  if (message_count_ == 0 || log_time > last_time_) last_time_ = log_time;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush();
}

void McapWriter::flush() {
  if (!file_) return;
  check_open();
  if (!chunk_.empty()) {
    // Taken out first: a chunk that fails to be written is not tried again.
    const std::string records = std::move(chunk_);
    const auto index_of_chunk = std::move(chunk_index_);
    chunk_.clear();
    chunk_index_.clear();
    std::string packed;
    if (options_.compression == "zstd") {
      packed.resize(ZSTD_compressBound(records.size()));
      const std::size_t n = ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), options_.zstd_level);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      packed.resize(n);
    } else {
      packed = records;
    }
    Builder b;
    b.u64(chunk_start_).u64(chunk_end_).u64(records.size()).u32(crc32_of(0, records)).str(options_.compression);
    b.u64(packed.size()).bytes(packed);
    ChunkIndex index{chunk_start_, chunk_end_, offset_, 1 + 8 + b.out.size(), {}, 0, packed.size(), records.size()};
    put(record_bytes(Op::Chunk, b.out));
    // The message indexes follow their chunk, one per channel in it.
    const uint64_t indexes_start = offset_;
    for (const auto& [channel, entries] : index_of_chunk) {
      Builder list;
      for (const auto& [time, at] : entries) list.u64(time).u64(at);
      Builder mi;
      mi.u16(channel).str(list.out);
      index.message_index_offsets[channel] = offset_;
      put(record_bytes(Op::MessageIndex, mi.out));
    }
    index.message_index_length = offset_ - indexes_start;
    chunk_indexes_.push_back(std::move(index));
  }
  // Into the kernel now: a recorder killed after this keeps the chunk.
  if (std::fflush(file_) != 0) {
    failed_ = true;
    throw std::runtime_error(std::string("writing the recording failed: ") + std::strerror(errno));
  }
}

void McapWriter::close() {
  if (!file_) return;
  try {
    if (!failed_) write_summary();
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0 && !failed_)
    throw std::runtime_error(std::string("closing the recording failed: ") + std::strerror(errno));
}

void McapWriter::write_summary() {
  flush();
  Builder end;
  end.u32(data_crc_);
  put(record_bytes(Op::DataEnd, end.out));

  // The summary section, its CRC running from its first byte through the footer's
  // summary_offset_start.
  const uint64_t summary_start = offset_;
  data_crc_ = 0;
  std::vector<std::tuple<Op, uint64_t, uint64_t>> groups;  // opcode, start, length
  auto group = [&](Op op, auto&& write_records) {
    const uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.emplace_back(op, start, offset_ - start);
  };
  group(Op::Schema, [&] {
    for (const auto& [id, content] : schemas_) put(record_bytes(Op::Schema, content));
  });
  group(Op::Channel, [&] {
    for (const auto& [id, content] : channels_) put(record_bytes(Op::Channel, content));
  });
  group(Op::Statistics, [&] {
    Builder counts;
    for (const auto& [id, n] : channel_counts_) counts.u16(id).u64(n);
    Builder s;
    s.u64(message_count_).u16(static_cast<uint16_t>(schemas_.size())).u32(static_cast<uint32_t>(channels_.size()));
    s.u32(0).u32(0).u32(static_cast<uint32_t>(chunk_indexes_.size()));  // attachments, metadata, chunks
    s.u64(first_time_).u64(last_time_).str(counts.out);
    put(record_bytes(Op::Statistics, s.out));
  });
  group(Op::ChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      Builder offsets;
      for (const auto& [channel, at] : c.message_index_offsets) offsets.u16(channel).u64(at);
      Builder b;
      b.u64(c.start_time).u64(c.end_time).u64(c.offset).u64(c.length).str(offsets.out).u64(c.message_index_length);
      b.str(options_.compression).u64(c.compressed_size).u64(c.uncompressed_size);
      put(record_bytes(Op::ChunkIndex, b.out));
    }
  });
  const uint64_t summary_offset_start = offset_;
  for (const auto& [op, start, length] : groups) {
    Builder b;
    b.u8(static_cast<uint8_t>(op)).u64(start).u64(length);
    put(record_bytes(Op::SummaryOffset, b.out));
  }
  Builder footer;
  footer.u8(static_cast<uint8_t>(Op::Footer)).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  put(footer.out);
  Builder crc;
  crc.u32(data_crc_);
  put(crc.out);
  put(mcap::kMagic);
  if (std::fflush(file_) != 0) {
    failed_ = true;
    throw std::runtime_error(std::string("writing the recording failed: ") + std::strerror(errno));
  }
}

}  // namespace exg::bag
