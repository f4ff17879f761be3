// Every dds_* return code is checked; a failure becomes a DdsError that carries
// DDS's own message (dds_strretcode).
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include <dds/dds.h>

namespace exg::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns `rc` when it is not negative; throws DdsError("<what>: <DDS message>") otherwise.
dds_return_t check(dds_return_t rc, std::string_view what);

}  // namespace exg::dds
