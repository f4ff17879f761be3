#include "runtime/dds/error.hpp"

namespace exg::dds {

namespace {

std::string explained(dds_return_t code) {
  std::string s = dds_strretcode(code);
  if (code == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    s += " (under EXG_SECURITY: the enclave's permissions do not grant this topic, or its identity was refused; "
         "`exg security create-enclave` grants a component the topics it declares)";
  return s;
}

}  // namespace

DdsError::DdsError(std::string_view what, dds_return_t code)
    : std::runtime_error(std::string(what) + ": " + explained(code)), code_(code) {}

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

}  // namespace exg::dds
