#include "runtime/dds/shared_memory.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <dds/ddsc/dds_loan_api.h>
#include <dds/ddsi/ddsi_serdata.h>
#ifdef DDS_HAS_SHM
#include <dds/ddsi/ddsi_shm_transport.h>
#endif

namespace exg::dds {

namespace {
// Set once, by apply_shared_memory before the process's first participant.
bool g_decided = false;
bool g_shared_memory_on = false;
std::string g_why_off;
}  // namespace

bool roudi_running(const std::string& path) {
  // RouDi listens on a datagram socket; one left behind by a RouDi that died refuses
  // the connection.
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path) return false;
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const bool up = connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  close(fd);
  return up;
}

std::string shared_memory_fragment(std::string& why_not) {
  why_not.clear();
  const char* env = std::getenv("EXG_SHM");
  const std::string_view v = env ? env : "";
  if (v.empty() || v == "0" || v == "off") return "";
  if (v != "1" && v != "on") throw std::runtime_error("EXG_SHM='" + std::string(v) + "' is not 0, 1, off or on");
#ifndef DDS_HAS_SHM
  why_not = "this Cyclone DDS was built without shared memory";
  return "";
#else
  if (const char* keystore = std::getenv("EXG_SECURITY"); keystore && *keystore) {
    why_not = "DDS Security is on (EXG_SECURITY), and shared memory would carry samples past its encryption";
    return "";
  }
  if (!roudi_running()) {
    why_not = "iox-roudi is not running (start it with `iox-roudi -c bringup/roudi.toml`)";
    return "";
  }
  // iceoryx warns, for every transient-local reader, that Cyclone asks it for more
  // history than the reader's queue holds (and clamps it, as it should): errors only.
  return "<SharedMemory><Enable>true</Enable><LogLevel>error</LogLevel></SharedMemory>";
#endif
}

void apply_shared_memory() {
  if (g_decided) return;
  g_decided = true;
  const std::string fragment = shared_memory_fragment(g_why_off);
  g_shared_memory_on = !fragment.empty();
  if (g_shared_memory_on)
    setenv("CYCLONEDDS_URI", (std::string(std::getenv("CYCLONEDDS_URI")) + "," + fragment).c_str(), 1);
  else if (!g_why_off.empty())
    std::fprintf(stderr, "warning: EXG_SHM is set but shared memory stays off: %s; DDS goes over the network\n",
                 g_why_off.c_str());
}

bool shared_memory_on() { return g_shared_memory_on; }
const std::string& shared_memory_why_off() { return g_why_off; }

void keep_keyed_writer_off_shared_memory(dds_qos_t* qos, const dds_topic_descriptor_t* type) {
  const bool fixed_size = (type->m_flagset & DDS_TOPIC_FIXED_SIZE) != 0;
  if (g_shared_memory_on && type->m_nkeys > 0 && !fixed_size) dds_qset_deadline(qos, DDS_SECS(10LL * 365 * 86400));
}

bool attach_shared_memory_copy(dds_entity_t writer, ddsi_serdata* sample, const uint8_t* cdr, size_t size) {
#ifdef DDS_HAS_SHM
  if (size < 4 || !dds_is_shared_memory_available(writer)) return true;
  void* chunk = nullptr;
  if (dds_loan_shared_memory_buffer(writer, size - 4, &chunk) != DDS_RETCODE_OK || !chunk) return false;
  std::memcpy(chunk, cdr + 4, size - 4);  // the readers take the header from their own type
  shm_set_data_state(chunk, IOX_CHUNK_CONTAINS_SERIALIZED_DATA);
  sample->iox_chunk = chunk;  // dds_writecdr publishes it and takes it over
#else
  (void)writer, (void)sample, (void)cdr, (void)size;
#endif
  return true;
}

}  // namespace exg::dds
