// runtime/dds: typed pub/sub on an executor, QoS profiles, services and clients.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <vector>

#include "runtime/dds/error.hpp"
#include "runtime/dds/service.hpp"
#include "tests/support/wait.hpp"

namespace exg::dds {
namespace {

using namespace std::chrono_literals;
using exg::msg::Chatter;
using exg::msg::GetStateReply;
using exg::msg::GetStateRequest;

// Each condition here comes within milliseconds; 5 s is for a loaded machine.
template <class Pred>
bool eventually(Pred p) {
  return exg::testing::eventually(p, 5s, 5ms);
}

TEST(Dds, ReaderCallbackRunsOnTheExecutorThread) {
  Participant pp("dds_test");
  Executor ex(pp);
  std::atomic<int> heard{0};
  std::atomic<bool> on_executor{false};
  Reader<Chatter> r(pp, ex, "exg/test/chatter", QosProfile::command, [&](const Chatter& m) {
    on_executor = ex.in_executor_thread();
    heard += static_cast<int>(m.count);
  });
  ex.start();
  Writer<Chatter> w(pp, "exg/test/chatter", QosProfile::command);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  for (int i = 1; i <= 3; ++i) w.write(Chatter{{}, static_cast<uint64_t>(i), "t", "x"});
  EXPECT_TRUE(eventually([&] { return heard == 6; }));
  EXPECT_TRUE(on_executor);
}

// The reused message of take_each carries each sample whole, nothing of the one
// before: a short text after a long one, a sequence after a longer one.
TEST(Dds, TakeEachReusesOneMessageWithoutLeftovers) {
  Participant pp("dds_test");
  Reader<exg::msg::Blob> r(pp, "exg/test/blobs", QosProfile::command);
  Writer<exg::msg::Blob> w(pp, "exg/test/blobs", QosProfile::command);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  exg::msg::Blob a, b;
  a.seq = 1, a.data.assign(5000, 7);
  b.seq = 2, b.data.assign(3, 9);
  w.write(a);
  w.write(b);
  std::vector<std::pair<uint64_t, std::vector<uint8_t>>> got;
  ASSERT_TRUE(eventually([&] {
    r.take_each([&](const exg::msg::Blob& m) { got.emplace_back(m.seq, m.data); });
    return got.size() == 2;
  }));
  EXPECT_EQ(got[0].first, 1u);
  EXPECT_EQ(got[0].second, a.data);
  EXPECT_EQ(got[1].first, 2u);
  EXPECT_EQ(got[1].second, b.data);
}

TEST(Dds, BorrowedSamplesAreViewedInPlaceAndStayValidWhileKept) {
  Participant pp("dds_test");
  Executor ex(pp);
  std::mutex m;
  std::vector<Borrowed<exg::msg::PointCloud>> kept;
  Reader<exg::msg::PointCloud> r(pp, ex, "exg/test/clouds", QosProfile::command,
                                 [&](Borrowed<exg::msg::PointCloud>&& c) {
                                   EXPECT_TRUE(static_cast<bool>(c));
                                   std::lock_guard lock(m);
                                   kept.push_back(std::move(c));
                                 });
  ex.start();
  Writer<exg::msg::PointCloud> w(pp, "exg/test/clouds", QosProfile::command);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  // Sizes from empty to a fused scene's. One participant: Cyclone delivers in the
  // process, the writer's serdata itself; a sample reassembled from the network is
  // borrowed by perception in fastdds_interop_test's components test (the sim's clouds
  // reach it only through the Fast DDS relay, another process).
  std::vector<exg::msg::PointCloud> sent(4);
  const size_t floats[] = {0, 3, 30'000, 171'000};
  for (size_t i = 0; i < sent.size(); ++i) {
    sent[i].header.frame_id = "world";
    sent[i].header.stamp.sec = static_cast<int32_t>(i);
    for (size_t j = 0; j < floats[i]; ++j) sent[i].points.push_back(static_cast<float>(i * 1000003 + j) * 0.5f);
    sent[i].normals = std::vector<float>(sent[i].points.rbegin(), sent[i].points.rend());
    sent[i].camera_origins = {{0.1 * static_cast<double>(i), 0.2, 0.3}};
    w.write(sent[i]);
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(m);
    return kept.size() == sent.size();
  }));
  ex.stop();
  // Every view is still its sample after the later ones arrived and the callbacks returned.
  for (size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_TRUE(exg::msg::Traits<exg::msg::PointCloud>::message(*kept[i]) == sent[i]);
  }
  Borrowed<exg::msg::PointCloud> moved = std::move(kept[3]);
  EXPECT_TRUE(static_cast<bool>(moved));
  EXPECT_EQ(moved->points.size(), floats[3]);
  EXPECT_EQ(moved->points.back(), sent[3].points.back());
  moved.reset();
  EXPECT_FALSE(static_cast<bool>(moved));
  EXPECT_TRUE(moved->points.empty());
}

TEST(Dds, StateQosGivesLateJoinersTheLastValue) {
  Participant pp("dds_test");
  Writer<Chatter> w(pp, "exg/test/state", QosProfile::state);
  w.write(Chatter{{}, 1, "t", "old"});
  w.write(Chatter{{}, 2, "t", "new"});
  Reader<Chatter> r(pp, "exg/test/state", QosProfile::state);
  std::vector<Chatter> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& m : r.take()) got.push_back(m);
    return !got.empty();
  }));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].text, "new");
}

TEST(Dds, TimersAndPostedWork) {
  Participant pp("dds_test");
  Executor ex(pp);
  std::atomic<int> ticks{0};
  const auto id = ex.add_timer(10ms, [&] { ++ticks; });
  ex.start();
  EXPECT_TRUE(eventually([&] { return ticks >= 3; }));
  ex.remove(id);
  const int after = ticks;
  // A second timer of the same period ticks five times: the removed one would have too.
  std::atomic<int> witness{0};
  const auto witness_id = ex.add_timer(10ms, [&] { ++witness; });
  EXPECT_TRUE(eventually([&] { return witness >= 5; }));
  ex.remove(witness_id);  // before `witness` goes out of scope
  EXPECT_EQ(ticks, after) << "no tick after remove()";
  std::promise<bool> ran;
  ex.post([&] { ran.set_value(ex.in_executor_thread()); });
  EXPECT_TRUE(ran.get_future().get());
}

TEST(Dds, ExceptionInCallbackDoesNotStopTheExecutor) {
  Participant pp("dds_test");
  Executor ex(pp);
  std::atomic<int> errors{0};
  ex.set_error_handler([&](const std::exception&) { ++errors; });
  ex.start();
  ex.post([] { throw std::runtime_error("bad"); });
  std::promise<void> ran;
  ex.post([&] { ran.set_value(); });
  ran.get_future().get();
  EXPECT_EQ(errors, 1);
}

TEST(Dds, ServiceAnswersAndCorrelates) {
  Participant pp("dds_test");
  Executor ex(pp);
  Service<GetStateRequest, GetStateReply> srv(pp, ex, "exg/test/get_state", [](const GetStateRequest&) {
    GetStateReply rep;
    rep.status.ok = true;
    rep.state = exg::msg::LifecycleStateId::ACTIVE;
    return rep;
  });
  ex.start();
  Client<GetStateRequest, GetStateReply> a(pp, "exg/test/get_state"), b(pp, "exg/test/get_state");
  for (int i = 0; i < 3; ++i) {
    auto ra = a.call({}, 5s);
    auto rb = b.call({}, 5s);
    EXPECT_TRUE(ra.status.ok);
    EXPECT_EQ(ra.state, exg::msg::LifecycleStateId::ACTIVE);
    EXPECT_EQ(ra.id.seq, static_cast<uint64_t>(i + 1));
    EXPECT_NE(ra.id.client, rb.id.client);
  }
}

TEST(Dds, HandlerExceptionBecomesAnErrorReply) {
  Participant pp("dds_test");
  Executor ex(pp);
  Service<GetStateRequest, GetStateReply> srv(pp, ex, "exg/test/throws", [](const GetStateRequest&) -> GetStateReply {
    throw std::invalid_argument("cloud is empty");
  });
  ex.start();
  Client<GetStateRequest, GetStateReply> c(pp, "exg/test/throws");
  auto rep = c.call({}, 5s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "cloud is empty");
  EXPECT_TRUE(c.call({}, 5s).status.message == "cloud is empty") << "the service stays up";
}

TEST(Dds, NoServerIsAClearError) {
  Participant pp("dds_test");
  Client<GetStateRequest, GetStateReply> c(pp, "exg/test/nobody");
  try {
    c.call({}, 300ms);
    FAIL() << "expected ServiceError";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ServiceError::Kind::no_server);
    EXPECT_STREQ(e.what(), "no server for service 'exg/test/nobody' (waited 0.3 s)");
  }
}

// A server that does not answer until released: a call to it can only time out or be
// abandoned. Release, declared after the service, lets it go before the service is
// destroyed, however the test ends.
class Held {
 public:
  void wait() { released_.wait(); }
  void release() { done_.set_value(); }

 private:
  std::promise<void> done_;
  std::shared_future<void> released_ = done_.get_future().share();
};
struct Release {
  explicit Release(Held& h) : held(h) {}
  ~Release() { held.release(); }
  Held& held;
};

TEST(Dds, SlowServerTimesOut) {
  Participant pp("dds_test");
  Executor ex(pp);
  Held held;  // the server answers only when the test is done with it
  Service<GetStateRequest, GetStateReply> srv(pp, ex, "exg/test/slow", [&held](const GetStateRequest&) {
    held.wait();
    return GetStateReply{};
  });
  const Release release(held);
  ex.start();
  Client<GetStateRequest, GetStateReply> c(pp, "exg/test/slow");
  ASSERT_TRUE(c.wait_for_server(5s));
  try {
    c.call({}, 500ms);
    FAIL() << "expected ServiceError";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ServiceError::Kind::timeout);
    EXPECT_STREQ(e.what(), "service 'exg/test/slow' did not answer within 0.5 s");
  }
}

TEST(Dds, AbandonedCallReturnsBeforeItsTimeout) {
  Participant pp("dds_test");
  Executor ex(pp);
  Held held;
  Service<GetStateRequest, GetStateReply> srv(pp, ex, "exg/test/stuck", [&held](const GetStateRequest&) {
    held.wait();
    return GetStateReply{};
  });
  const Release release(held);
  ex.start();
  Client<GetStateRequest, GetStateReply> c(pp, "exg/test/stuck");
  ASSERT_TRUE(c.wait_for_server(5s));
  const auto start = std::chrono::steady_clock::now();
  const auto give_up_at = start + 300ms;  // e.g. the server's process was reported lost
  try {
    c.call({}, 10s, [&] { return std::chrono::steady_clock::now() >= give_up_at; });
    FAIL() << "expected ServiceError";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ServiceError::Kind::abandoned);
    EXPECT_STREQ(e.what(), "call to service 'exg/test/stuck' abandoned");
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, 8s) << "it waited for the call's 10 s timeout";
}

TEST(Dds, ErrorsCarryDdsMessage) {
  try {
    check(DDS_RETCODE_BAD_PARAMETER, "doing something");
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_STREQ(e.what(), "doing something: Bad Parameter");
  }
  Participant pp("dds_test");
  try {
    Writer<Chatter> w(pp, "exg/bad topic*name", QosProfile::sensor);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.what(), "creating topic 'exg/bad topic*name' of type exg::msg::Chatter: Bad Parameter");
  }
}

TEST(Dds, BadDomainFromEnvironment) {
  const std::string saved = std::getenv("EXG_DOMAIN") ? std::getenv("EXG_DOMAIN") : "";
  setenv("EXG_DOMAIN", "999", 1);
  EXPECT_THROW(Participant::domain_from_env(), std::runtime_error);
  setenv("EXG_DOMAIN", "12", 1);
  EXPECT_EQ(Participant::domain_from_env(), 12);
  setenv("EXG_DOMAIN", saved.c_str(), 1);
}

// More than one computer: bringup/cyclonedds-net.xml with EXG_PEERS' peers and
// EXG_INTERFACE (the two-namespace test runs whole systems on it).
TEST(Dds, NetworkConfigurationNamesEveryPeer) {
  const std::string file = "file://" EXG_SOURCE_DIR "/bringup/cyclonedds-net.xml,";
  EXPECT_EQ(network_config_uri("10.0.0.1,cell-b.local", "eth0"),
            file + "<General><Interfaces><NetworkInterface name=\"eth0\"/></Interfaces></General><Discovery><Peers>"
                   "<Peer address=\"10.0.0.1\"/><Peer address=\"cell-b.local\"/></Peers></Discovery>");
  EXPECT_EQ(network_config_uri("10.0.0.2", ""), file + "<Discovery><Peers><Peer address=\"10.0.0.2\"/></Peers></Discovery>");
  EXPECT_EQ(network_config_uri(" 10.0.0.1, 10.0.0.2 ", ""), network_config_uri("10.0.0.1,10.0.0.2", ""));
  EXPECT_THROW(network_config_uri("10.0.0.1,", ""), std::runtime_error);
  EXPECT_THROW(network_config_uri("10.0.0.1", "eth0\"/><x"), std::runtime_error);
}

}  // namespace
}  // namespace exg::dds
