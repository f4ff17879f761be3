// The MCAP file format, version 1 (https://mcap.dev/spec): record opcodes and the
// little-endian primitives records are made of. Shared by McapWriter and McapReader.
#pragma once
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace exg::bag::mcap {

// The 8 bytes a file starts and ends with.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Op : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// Appends the primitives of a record's content.
class Builder {
 public:
  Builder& u8(uint8_t v) { return raw(&v, 1); }
  Builder& u16(uint16_t v) { return raw(&v, 2); }  // little-endian: this is x86-64 and aarch64
  Builder& u32(uint32_t v) { return raw(&v, 4); }
  Builder& u64(uint64_t v) { return raw(&v, 8); }
  // uint32 length, then the bytes.
  Builder& str(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    return raw(s.data(), s.size());
  }
  Builder& bytes(std::string_view s) { return raw(s.data(), s.size()); }
  // uint32 byte length, then key and value strings.
  Builder& string_map(const std::map<std::string, std::string>& m) {
    Builder inner;
    for (const auto& [k, v] : m) inner.str(k).str(v);
    return str(inner.out);
  }
  Builder& raw(const void* p, std::size_t n) {
    out.append(static_cast<const char*>(p), n);
    return *this;
  }
  std::string out;
};

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads the primitives of a record's content; throws FormatError past its end.
class Cursor {
 public:
  explicit Cursor(std::string_view data) : data_(data) {}
  uint8_t u8() { return get<uint8_t>(); }
  uint16_t u16() { return get<uint16_t>(); }
  uint32_t u32() { return get<uint32_t>(); }
  uint64_t u64() { return get<uint64_t>(); }
  std::string_view str() { return take(u32()); }
  std::map<std::string, std::string> string_map() {
    Cursor inner(take(u32()));
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      std::string k(inner.str());
      m[k] = std::string(inner.str());
    }
    return m;
  }
  std::string_view take(std::size_t n) {
    if (n > data_.size() - pos_) throw FormatError("a record is shorter than its fields");
    const auto s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string_view rest() { return take(data_.size() - pos_); }
  bool done() const { return pos_ == data_.size(); }

 private:
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string_view data_;
  std::size_t pos_ = 0;
};

}  // namespace exg::bag::mcap
