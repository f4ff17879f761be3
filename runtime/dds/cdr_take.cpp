#include "runtime/dds/cdr_take.hpp"

#include <array>
#include <utility>

#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"

namespace exg::dds {

ReceivedCdr::ReceivedCdr(ddsi_serdata* sample) {
  size_ = ddsi_serdata_size(sample);
  ddsrt_iovec_t ref{};
  held_ = ddsi_serdata_to_ser_ref(sample, 0, size_, &ref);  // Cyclone's bytes, not a copy
  bytes_ = static_cast<const uint8_t*>(ref.iov_base);
}

ReceivedCdr::~ReceivedCdr() { release(); }

ReceivedCdr::ReceivedCdr(ReceivedCdr&& o) noexcept
    : held_(std::exchange(o.held_, nullptr)), bytes_(std::exchange(o.bytes_, nullptr)), size_(std::exchange(o.size_, 0)) {}

ReceivedCdr& ReceivedCdr::operator=(ReceivedCdr&& o) noexcept {
  if (this != &o) {
    release();
    held_ = std::exchange(o.held_, nullptr);
    bytes_ = std::exchange(o.bytes_, nullptr);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

void ReceivedCdr::release() {
  if (!held_) return;
  ddsrt_iovec_t ref{};
  ref.iov_base = const_cast<uint8_t*>(bytes_);
  ref.iov_len = static_cast<decltype(ref.iov_len)>(size_);
  ddsi_serdata_to_ser_unref(held_, &ref);
  held_ = nullptr;
}

const char* ReceivedCdr::problem() const {
  if (size_ < 4) return "no encapsulation header";
  const uint16_t id = static_cast<uint16_t>(bytes_[0] << 8 | bytes_[1]);
  if (id != msg::kCdrLe && id != msg::kCdrBe && id != msg::kCdr2Le && id != msg::kCdr2Be)
    return "an encapsulation other than plain CDR";
  return nullptr;
}

msg::CdrReader ReceivedCdr::reader() const {
  const uint16_t id = static_cast<uint16_t>(bytes_[0] << 8 | bytes_[1]);
  return msg::CdrReader(bytes_ + 4, size_ - 4, id == msg::kCdr2Le || id == msg::kCdr2Be);
}

void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<const char*(ReceivedCdr&)>& read) {
  constexpr uint32_t kBatch = 16;
  while (true) {
    std::array<ddsi_serdata*, kBatch> samples{};
    std::array<dds_sample_info_t, kBatch> infos;
    const dds_return_t n = dds_takecdr(reader, samples.data(), kBatch, infos.data(), DDS_ANY_STATE);
    if (n < 0) throw DdsError("taking from '" + topic + "'", n);
    struct Unref {  // every sample taken is released, also when read throws
      std::array<ddsi_serdata*, kBatch>& s;
      size_t n;
      ~Unref() {
        for (size_t i = 0; i < n; ++i) ddsi_serdata_unref(s[i]);
      }
    } unref{samples, static_cast<size_t>(n)};
    for (size_t i = 0; i < unref.n; ++i) {
      if (!infos[i].valid_data) continue;
      ReceivedCdr bytes(samples[i]);
      const char* why = bytes.problem();
      if (!why) why = read(bytes);
      if (why) spdlog::warn("dropped a sample of {} on '{}': {}", type_name, topic, why);
    }
    if (unref.n < kBatch) return;
  }
}

void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<bool(msg::CdrReader&)>& read) {
  take_cdr(reader, topic, type_name, [&](ReceivedCdr& bytes) -> const char* {
    msg::CdrReader r = bytes.reader();
    if (read(r)) return nullptr;
    return r.error() ? r.error() : "unreadable";
  });
}

}  // namespace exg::dds
