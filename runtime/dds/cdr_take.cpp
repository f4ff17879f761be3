#include "runtime/dds/cdr_take.hpp"

#include <array>
#include <cstring>
#include <tuple>
#include <utility>

#include <dds/ddsi/ddsi_serdata.h>
#ifdef DDS_HAS_SHM
#include <dds/ddsi/ddsi_shm_transport.h>
#endif
#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"

namespace exg::dds {

namespace {

// The bytes to_ser_ref lent for `size` bytes of `sample`, and the reference it gave.
std::pair<ddsi_serdata*, const uint8_t*> lend(ddsi_serdata* sample, size_t size) {
  ddsrt_iovec_t ref{};
  ddsi_serdata* held = ddsi_serdata_to_ser_ref(sample, 0, size, &ref);  // Cyclone's bytes, not a copy
  return {held, static_cast<const uint8_t*>(ref.iov_base)};
}

}  // namespace

ReceivedCdr::ReceivedCdr(ddsi_serdata* sample) {
#ifdef DDS_HAS_SHM
  if (sample->iox_chunk) {
    const iceoryx_header_t* chunk = iceoryx_header_from_chunk(sample->iox_chunk);
    if (chunk->shm_data_state == IOX_CHUNK_CONTAINS_SERIALIZED_DATA) {
      // A type that is not fixed-size: the writer serialised it into the chunk, which
      // is kept (with the sample) and read in place; Cyclone's sample holds only the
      // encapsulation header.
      std::tie(held_, header_) = lend(sample, 4);
      sample_ = ddsi_serdata_ref(sample);
      payload_ = static_cast<const uint8_t*>(sample->iox_chunk);
      payload_size_ = chunk->data_size;
      return;
    }
    if (chunk->shm_data_state != IOX_CHUNK_CONTAINS_RAW_DATA) {
      problem_ = "a shared-memory chunk that holds no sample";
      return;
    }
    // idlc's C struct of a fixed-size type, as its writer lent it: serialised once here
    // for a reader that wants CDR (the typed readers take those types as the struct).
    derived_ = ddsi_serdata_from_sample(sample->type, SDK_DATA, sample->iox_chunk);
    if (!derived_) {
      problem_ = "a shared-memory sample Cyclone could not serialise";
      return;
    }
    sample = derived_;
  }
#endif
  const size_t size = ddsi_serdata_size(sample);
  if (size < 4) {
    problem_ = "no encapsulation header";
    return;
  }
  std::tie(held_, header_) = lend(sample, size);
  payload_ = header_ + 4;
  payload_size_ = size - 4;
}

ReceivedCdr::~ReceivedCdr() { release(); }

ReceivedCdr::ReceivedCdr(ReceivedCdr&& o) noexcept { *this = std::move(o); }

ReceivedCdr& ReceivedCdr::operator=(ReceivedCdr&& o) noexcept {
  if (this != &o) {
    release();
    held_ = std::exchange(o.held_, nullptr);
    sample_ = std::exchange(o.sample_, nullptr);
    derived_ = std::exchange(o.derived_, nullptr);
    header_ = std::exchange(o.header_, nullptr);
    payload_ = std::exchange(o.payload_, nullptr);
    payload_size_ = std::exchange(o.payload_size_, 0);
    problem_ = std::exchange(o.problem_, nullptr);
  }
  return *this;
}

void ReceivedCdr::release() {
  if (held_) {
    // to_ser_unref wants back what to_ser_ref lent: the header and, unless the
    // payload is in a chunk, the payload after it.
    ddsrt_iovec_t ref{};
    ref.iov_base = const_cast<uint8_t*>(header_);
    ref.iov_len = static_cast<decltype(ref.iov_len)>(sample_ ? 4 : 4 + payload_size_);
    ddsi_serdata_to_ser_unref(held_, &ref);
  }
  if (sample_) ddsi_serdata_unref(sample_);
  if (derived_) ddsi_serdata_unref(derived_);
  held_ = sample_ = derived_ = nullptr;
  header_ = payload_ = nullptr;
  payload_size_ = 0;
}

const char* ReceivedCdr::problem() const {
  if (problem_) return problem_;
  const uint16_t id = static_cast<uint16_t>(header_[0] << 8 | header_[1]);
  if (id != msg::kCdrLe && id != msg::kCdrBe && id != msg::kCdr2Le && id != msg::kCdr2Be)
    return "an encapsulation other than plain CDR";
  return nullptr;
}

msg::CdrReader ReceivedCdr::reader() const {
  const uint16_t id = static_cast<uint16_t>(header_[0] << 8 | header_[1]);
  return msg::CdrReader(payload_, payload_size_, id == msg::kCdr2Le || id == msg::kCdr2Be);
}

void ReceivedCdr::copy_to(std::string& out) const {
  out.resize(size());
  if (out.empty()) return;
  std::memcpy(out.data(), header_, 4);
  std::memcpy(out.data() + 4, payload_, payload_size_);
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
