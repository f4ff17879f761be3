#include "runtime/dds/cdr_take.hpp"

#include <array>

#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"

namespace exg::dds {
namespace {

// Why a sample cannot be read, or nullptr once `read` took it.
const char* read_one(ddsi_serdata* sample, const std::function<bool(msg::CdrReader&)>& read) {
  const uint32_t size = ddsi_serdata_size(sample);
  ddsrt_iovec_t ref{};
  ddsi_serdata* held = ddsi_serdata_to_ser_ref(sample, 0, size, &ref);  // Cyclone's bytes, not a copy
  struct Release {
    ddsi_serdata* d;
    ddsrt_iovec_t& r;
    ~Release() { ddsi_serdata_to_ser_unref(d, &r); }
  } release{held, ref};
  if (size < 4) return "no encapsulation header";
  const auto* bytes = static_cast<const uint8_t*>(ref.iov_base);
  const uint16_t id = static_cast<uint16_t>(bytes[0] << 8 | bytes[1]);
  if (id != msg::kCdrLe && id != msg::kCdrBe && id != msg::kCdr2Le && id != msg::kCdr2Be)
    return "an encapsulation other than plain CDR";
  msg::CdrReader r(bytes + 4, size - 4, id == msg::kCdr2Le || id == msg::kCdr2Be);
  if (read(r)) return nullptr;
  return r.error() ? r.error() : "unreadable";
}

}  // namespace

void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<bool(msg::CdrReader&)>& read) {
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
    for (size_t i = 0; i < unref.n; ++i)
      if (infos[i].valid_data)
        if (const char* why = read_one(samples[i], read))
          spdlog::warn("dropped a sample of {} on '{}': {}", type_name, topic, why);
    if (unref.n < kBatch) return;
  }
}

}  // namespace exg::dds
