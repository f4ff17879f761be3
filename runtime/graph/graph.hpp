// The DDS graph as discovery sees it: participants, topics, types, endpoints and
// their QoS, from the built-in topics DCPSParticipant, DCPSPublication and
// DCPSSubscription. Includes processes exgrasp did not write (ddsperf, ...).
#pragma once
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "runtime/dds/participant.hpp"

namespace exg::graph {

struct ParticipantInfo {
  std::string guid;
  std::string name;  // entity name QoS, or empty
  std::string user_data;
};

struct EndpointQos {
  std::string reliability;  // reliable | best_effort
  std::string durability;   // volatile | transient_local | transient | persistent
  std::string history;      // keep_last N | keep_all
  bool reliable() const { return reliability == "reliable"; }
  bool transient_local() const { return durability != "volatile"; }
};

struct EndpointInfo {
  std::string guid;
  std::string participant_guid;
  std::string participant_name;
  std::string topic;
  std::string type;
  bool is_writer = false;
  EndpointQos qos;
};

struct TopicInfo {
  std::string name;
  std::vector<std::string> types;  // normally one
  std::vector<EndpointInfo> writers;
  std::vector<EndpointInfo> readers;
};

class Graph {
 public:
  // Observes the domain of `participant`; its own entities are left out.
  explicit Graph(dds::Participant& participant);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  // Reads what discovery learned since the last call; true if anything changed.
  bool update();
  // Updates for `d`: discovery on loopback takes a few hundred milliseconds.
  void wait(std::chrono::milliseconds d);
  // Updates until discovery has settled: another participant is known and nothing
  // was learned for `quiet` (a participant's endpoints follow it within tens of
  // milliseconds on loopback). False when `limit` passed first, as on an empty domain.
  bool settle(std::chrono::milliseconds limit, std::chrono::milliseconds quiet = std::chrono::milliseconds(250));

  std::vector<ParticipantInfo> participants() const;
  std::vector<EndpointInfo> endpoints() const;
  std::map<std::string, TopicInfo> topics() const;

 private:
  dds::Participant& participant_;
  std::string own_guid_;
  dds_entity_t participant_reader_, publication_reader_, subscription_reader_;
  std::map<std::string, ParticipantInfo> participants_;
  std::map<std::string, EndpointInfo> endpoints_;
};

std::string to_string(const dds_guid_t& guid);

// QoS for a reader that matches every writer of `topic` that `g` knows and gets their
// history (keep last `depth`); the caller deletes it.
dds_qos_t* matching_reader_qos(const Graph& g, const std::string& topic, int depth);

}  // namespace exg::graph
