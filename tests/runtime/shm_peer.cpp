// The other process of shared_memory_test: on EXG_DOMAIN, with whatever EXG_SHM says,
// writes the cloud shm_cloud(n) and a heartbeat (a keyed type) every 20 ms, n = 0, 1, ...,
// until SIGINT or SIGTERM. First it prints whether each writer has shared memory.
//   shm_peer POINTS
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <dds/ddsc/dds_loan_api.h>

#include "runtime/dds/participant.hpp"
#include "runtime/dds/writer.hpp"
#include "tests/runtime/shm_cloud.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: shm_peer POINTS\n");
    return 2;
  }
  const size_t points = std::strtoul(argv[1], nullptr, 10);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  exg::dds::Participant pp("exg/shm_peer", exg::dds::Participant::domain_from_env());
  exg::dds::Writer<exg::msg::PointCloud> clouds(pp, "exg/test/shm/points", exg::dds::QosProfile::sensor);
  exg::dds::Writer<exg::msg::Heartbeat> beats(pp, "exg/test/shm/heartbeat", exg::dds::QosProfile::sensor);
  std::printf("clouds shared memory: %d\nheartbeats shared memory: %d\n",
              dds_is_shared_memory_available(clouds.handle()), dds_is_shared_memory_available(beats.handle()));
  std::fflush(stdout);
  for (uint32_t n = 0; !g_stop; ++n) {
    clouds.write(exg::testing::shm_cloud(n, points));
    exg::msg::Heartbeat hb;
    hb.component = "shm_peer";
    hb.incarnation = n;
    beats.write(hb);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a publisher's period, not a wait
  }
  return 0;
}
