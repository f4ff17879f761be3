// Taking samples as CDR, for Reader<T>: each received sample is read from Cyclone's
// own received copy, either deserialised once straight into the C++ message (the
// generated Traits<T>::cdr_read), never through idlc's C struct, or viewed in place.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include <dds/dds.h>

#include "exg/msg/cdr.hpp"

struct ddsi_serdata;

namespace exg::dds {

// A taken sample's CDR bytes, in Cyclone's buffer: holding one keeps the bytes (a
// reference on Cyclone's sample), so a view into them stays valid as long as it.
// A sample that came over shared memory (iceoryx) is read in the chunk it came in:
// its payload is there, serialised by the writer, and only the encapsulation header
// is in Cyclone's sample, and the chunk is the reader's: keep one no longer than the
// reader it was taken from. Move-only.
class ReceivedCdr {
 public:
  explicit ReceivedCdr(ddsi_serdata* sample);  // takes a reference of its own
  ~ReceivedCdr();
  ReceivedCdr(ReceivedCdr&& o) noexcept;
  ReceivedCdr& operator=(ReceivedCdr&& o) noexcept;
  ReceivedCdr(const ReceivedCdr&) = delete;
  ReceivedCdr& operator=(const ReceivedCdr&) = delete;

  // Why the bytes are not a plain CDR sample; nullptr when they are.
  const char* problem() const;
  // A reader over the payload (after the encapsulation header); only when !problem().
  msg::CdrReader reader() const;
  // The serialised size, encapsulation header included (0 when nothing is held).
  size_t size() const { return payload_ ? 4 + payload_size_ : 0; }
  // Whether the payload is read where it came, in a shared-memory chunk.
  bool in_shared_memory() const { return sample_ != nullptr; }
  // The whole serialised sample, header and payload, as it would go on the wire.
  void copy_to(std::string& out) const;

 private:
  void release();
  ddsi_serdata* held_ = nullptr;     // the reference to_ser_ref gave, for the header (and payload)
  ddsi_serdata* sample_ = nullptr;   // a reference on the sample whose chunk holds the payload
  ddsi_serdata* derived_ = nullptr;  // a sample serialised here from a chunk holding idlc's C struct
  const uint8_t* header_ = nullptr;
  const uint8_t* payload_ = nullptr;
  size_t payload_size_ = 0;
  const char* problem_ = nullptr;  // set when the bytes could not be found at all
};

// Takes every available sample of `reader` and calls read(its bytes) for each valid
// one, in order; `read` returns why it refused the sample, or nullptr. Cyclone has
// validated the payload and put it in this machine's byte order when it received it.
// A refused sample is dropped with a warning naming `type_name`, `topic` and the
// reason. `read` may move the bytes away to keep them.
// @throws DdsError when the take fails; whatever `read` throws (every sample taken
// is released first).
void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<const char*(ReceivedCdr&)>& read);

// The same, for a reader that deserialises: `read` gets a CdrReader over each
// payload and returns whether it took the sample.
void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<bool(msg::CdrReader&)>& read);

}  // namespace exg::dds
