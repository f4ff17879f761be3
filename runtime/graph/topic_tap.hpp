// Raw subscriptions to DDS topics as discovery finds them: each sample's CDR bytes as
// they came off the wire (the 4-byte encapsulation header first), never deserialised,
// for the programs that pass messages on without reading them: the recorder and the
// Foxglove bridge. A topic of a type exgrasp does not know is skipped with a warning
// (Cyclone 0.10 resolves its type object but gives no IDL to hand on as a schema).
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "exg/msg/type_registry.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/graph/graph.hpp"

namespace exg::graph {

struct TappedTopic {
  std::string name;
  const msg::TypeInfo* type = nullptr;
  EndpointQos qos;  // the first writer's, as discovery gave it
};

class TopicTap {
 public:
  using Wanted = std::function<bool(const std::string& topic)>;
  using Warn = std::function<void(const std::string&)>;
  // Samples wait in each reader's history of `depth` until taken.
  TopicTap(dds::Participant& participant, Wanted wanted, int depth, Warn warn);
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;

  // Subscribes to the wanted topics that discovery found since the last call, and
  // returns them (valid until the tap forgets them).
  std::vector<const TappedTopic*> subscribe_new();
  // Unsubscribes from topics no writer writes any more, as discovery stood at the last
  // subscribe_new(), and returns their names; a topic that comes back is new again.
  // (The recorder keeps its topics instead.)
  std::vector<std::string> forget_gone();
  // Waits up to `limit` for a sample on any topic.
  void wait(std::chrono::milliseconds limit);
  using Visit = std::function<void(const TappedTopic& topic, std::string_view cdr, int64_t source_timestamp_ns)>;
  // Takes every sample that arrived and hands each to `visit`; returns how many.
  std::size_t take(const Visit& visit);

  // True when every writer discovery knows on a tapped topic is matched: from then on
  // nothing they write is missed.
  bool matched() const;
  std::vector<std::string> topics() const;
  bool skipped(const std::string& topic) const { return skipped_.count(topic) != 0; }

 private:
  struct Tap {
    TappedTopic topic;
    dds_entity_t dds_topic = 0;  // deleted with the tap: Cyclone makes one per dds_create_topic
    dds_entity_t reader = 0;
    dds_entity_t condition = 0;
  };
  std::size_t take_from(Tap& tap, const Visit& visit);
  void release(Tap& tap);

  dds::Participant& participant_;
  Wanted wanted_;
  int depth_;
  Warn warn_;
  Graph graph_;
  dds_entity_t waitset_ = 0;
  std::map<std::string, Tap> taps_;  // by topic
  std::set<std::string> skipped_;
  std::string buffer_;
};

}  // namespace exg::graph
