// Cyclone's shared-memory transport (EXG_SHM=1, runtime/dds/shared_memory.hpp) between
// two real processes and a real iox-roudi: clouds (not fixed-size) come through it and
// read back value for value, typed and borrowed in place in the chunk; a keyed type
// (Heartbeat), which Cyclone 0.10.2 cannot carry that way, still comes, over loopback;
// and shared memory stays off, saying why, where it cannot serve.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <dds/ddsc/dds_loan_api.h>

#include "runtime/dds/borrowed.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/reader.hpp"
#include "runtime/dds/shared_memory.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/runtime/shm_cloud.hpp"
#include "tests/support/wait.hpp"

namespace exg::dds {
namespace {

using namespace std::chrono_literals;
constexpr size_t kPoints = 57000;  // about the sim's fused cloud: 1.4 MB with normals

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The cloud the peer wrote with the stamp `c` has.
msg::PointCloud as_sent(const msg::PointCloud& c) {
  return exg::testing::shm_cloud(static_cast<uint32_t>(c.header.stamp.sec), kPoints);
}

// Takes clouds in place until one is kept in `kept` or `limit` passes; `in_chunk` says
// whether its payload was in a shared-memory chunk.
bool borrow_cloud(Reader<msg::PointCloud>& clouds, Borrowed<msg::PointCloud>& kept, bool& in_chunk,
                  std::chrono::seconds limit) {
  return exg::testing::eventually(
      [&] {
        take_cdr(clouds.handle(), clouds.topic(), "PointCloud", [&](ReceivedCdr& bytes) -> const char* {
          in_chunk = bytes.in_shared_memory();
          return kept.read(bytes);
        });
        return bool(kept);
      },
      limit);
}

TEST(SharedMemory, StaysOffAndSaysWhy) {
  std::string why;
  setenv("EXG_SHM", "1", 1);
  setenv("EXG_SECURITY", "/nonexistent", 1);
  EXPECT_EQ(shared_memory_fragment(why), "");
  EXPECT_NE(why.find("DDS Security"), std::string::npos) << why;
  unsetenv("EXG_SECURITY");
  setenv("EXG_SHM", "0", 1);
  EXPECT_EQ(shared_memory_fragment(why), "");
  EXPECT_EQ(why, "");
  setenv("EXG_SHM", "yes", 1);
  EXPECT_THROW(shared_memory_fragment(why), std::runtime_error);
  unsetenv("EXG_SHM");
  EXPECT_FALSE(shared_memory_on());
}

// Whether iox-roudi runs is read from its socket: one that is not there, or that no
// RouDi holds (left by one that died), is no RouDi.
TEST(SharedMemory, ARoudiIsASocketSomeoneHolds) {
  EXPECT_TRUE(roudi_running());  // the fixture's
  const std::string path = ::testing::TempDir() + "/shm_test_socket." + std::to_string(getpid());
  EXPECT_FALSE(roudi_running(path));  // none there
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path.c_str());
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_TRUE(roudi_running(path));  // held
  close(fd);
  EXPECT_FALSE(roudi_running(path));  // left behind, as by a RouDi that died
  unlink(path.c_str());
}

TEST(SharedMemory, CloudsAndHeartbeatsCrossBetweenProcesses) {
  const std::string dir = ::testing::TempDir();
  // ctest's fixture (tests/runtime/roudi_fixture.sh) starts it before and stops it after.
  ASSERT_TRUE(roudi_running()) << "no iox-roudi runs (ctest's shared_memory_roudi_start starts one)";
  setenv("EXG_SHM", "1", 1);  // for this process and the peer
  {
    exg::testing::Background peer(SHM_PEER, {std::to_string(kPoints)}, dir + "/shm_peer.log");
    Participant pp("shm_test");
    EXPECT_TRUE(shared_memory_on());
    Reader<msg::PointCloud> clouds(pp, "exg/test/shm/points", QosProfile::sensor);
    Reader<msg::Heartbeat> beats(pp, "exg/test/shm/heartbeat", QosProfile::sensor);
    EXPECT_TRUE(dds_is_shared_memory_available(clouds.handle()));

    // Typed: read from the chunk into the message.
    std::vector<msg::PointCloud> got;
    ASSERT_TRUE(exg::testing::eventually([&] { return !(got = clouds.take()).empty(); }, 30s))
        << "no cloud; the peer said: " << slurp(dir + "/shm_peer.log");
    EXPECT_EQ(got.back(), as_sent(got.back()));

    // Borrowed: viewed in the chunk, which the Borrowed keeps.
    Borrowed<msg::PointCloud> kept;
    bool in_chunk = false;
    ASSERT_TRUE(borrow_cloud(clouds, kept, in_chunk, 10s));
    EXPECT_TRUE(in_chunk);
    const msg::PointCloud viewed = msg::Traits<msg::PointCloud>::message(*kept);
    EXPECT_EQ(viewed, as_sent(viewed));
    kept.reset();

    std::vector<msg::Heartbeat> hb;
    ASSERT_TRUE(exg::testing::eventually([&] { return !(hb = beats.take()).empty(); }, 10s));
    EXPECT_EQ(hb.back().component, "shm_peer");

    // Recorded from shared memory (exg bag record copies each sample out of its chunk)
    // and played back into it (exg bag play lends each replayed sample a chunk: without
    // one, readers in other processes that take the topic that way get nothing).
    // Recording until the peer has sent ten more clouds once the recorder says it records,
    // however long its discovery took, then stopped with SIGINT as a user would.
    const std::string bag = dir + "/shm_test_" + std::to_string(getpid()) + ".mcap";
    const std::string record_log = dir + "/shm_record.log";
    {
      exg::testing::Background recorder({"bag", "record", "-o", bag, "exg/test/shm/points"}, record_log);
      ASSERT_TRUE(exg::testing::eventually(
          [&] { return slurp(record_log).find("recording 1 topic(s)") != std::string::npos; }, 30s))
          << slurp(record_log);
      clouds.take();
      std::size_t sent_since = 0;
      ASSERT_TRUE(exg::testing::eventually([&] { return (sent_since += clouds.take().size()) >= 10; }, 30s));
      const int status = recorder.stop();
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(record_log);
    }

    EXPECT_EQ(peer.stop(), 0);
    const std::string said = slurp(dir + "/shm_peer.log");
    EXPECT_NE(said.find("clouds shared memory: 1"), std::string::npos) << said;
    EXPECT_NE(said.find("heartbeats shared memory: 0"), std::string::npos) << said;

    clouds.take();  // what the peer wrote; from here on only the replay writes
    exg::testing::Background play({"bag", "play", bag}, dir + "/shm_play.log");
    ASSERT_TRUE(borrow_cloud(clouds, kept, in_chunk, 20s)) << "nothing replayed: " << slurp(dir + "/shm_play.log");
    EXPECT_TRUE(in_chunk);
    const msg::PointCloud replayed = msg::Traits<msg::PointCloud>::message(*kept);
    EXPECT_EQ(replayed, as_sent(replayed));
    kept.reset();
    std::remove(bag.c_str());
  }
  unsetenv("EXG_SHM");
}

}  // namespace
}  // namespace exg::dds
