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

}  // namespace
}  // namespace exg::graph
