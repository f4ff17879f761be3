// Discovery sees other participants' endpoints with type and QoS.
#include <gtest/gtest.h>

#include "runtime/dds/writer.hpp"
#include "runtime/graph/graph.hpp"

namespace exg::graph {
namespace {

TEST(Graph, SeesTopicsTypesAndQos) {
  dds::Participant other("exg/other");
  dds::Writer<exg::msg::Chatter> w(other, "exg/graph_test/chatter", dds::QosProfile::state);
  dds::Participant me("exg/observer");
  Graph g(me);
  std::map<std::string, TopicInfo> topics;
  for (int i = 0; i < 50 && !topics.count("exg/graph_test/chatter"); ++i) {
    g.wait(std::chrono::milliseconds(50));
    topics = g.topics();
  }
  ASSERT_TRUE(topics.count("exg/graph_test/chatter"));
  const auto& t = topics["exg/graph_test/chatter"];
  EXPECT_EQ(t.types, std::vector<std::string>{"exg::msg::Chatter"});
  ASSERT_EQ(t.writers.size(), 1u);
  EXPECT_EQ(t.writers[0].participant_name, "exg/other");
  EXPECT_EQ(t.writers[0].qos.reliability, "reliable");
  EXPECT_EQ(t.writers[0].qos.durability, "transient_local");
  EXPECT_EQ(t.writers[0].qos.history, "keep_last 1");
  bool found = false;
  for (const auto& p : g.participants()) found = found || p.name == "exg/other";
  EXPECT_TRUE(found);
}

TEST(Graph, SettlesOnceDiscoveryGoesQuiet) {
  dds::Participant other("exg/other");
  dds::Writer<exg::msg::Chatter> w(other, "exg/graph_test/settle", dds::QosProfile::state);
  dds::Participant me("exg/observer");
  Graph g(me);
  ASSERT_TRUE(g.settle(std::chrono::seconds(10)));
  EXPECT_TRUE(g.topics().count("exg/graph_test/settle")) << "settled before the writer was known";
}

TEST(Graph, AnEmptyDomainDoesNotSettle) {
  dds::Participant alone("exg/observer", 231);  // a domain no other test uses (demo_test uses 230)
  Graph g(alone);
  EXPECT_FALSE(g.settle(std::chrono::milliseconds(300)));
  EXPECT_TRUE(g.participants().empty());
}

}  // namespace
}  // namespace exg::graph
