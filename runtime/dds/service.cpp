#include "runtime/dds/service.hpp"

#include <atomic>
#include <random>
#include <unistd.h>

namespace exg::dds {

std::string make_client_id() {
  static std::atomic<uint64_t> counter{0};
  static const uint64_t salt = std::random_device{}();
  return std::to_string(getpid()) + "-" + std::to_string(salt % 1000000) + "-" + std::to_string(++counter);
}

}  // namespace exg::dds
