#include "runtime/graph/graph.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "runtime/dds/error.hpp"

namespace exg::graph {

namespace {

EndpointQos read_qos(const dds_qos_t* q) {
  EndpointQos out{"best_effort", "volatile", "keep_last 1"};
  dds_reliability_kind_t rel;
  dds_duration_t block;
  if (dds_qget_reliability(q, &rel, &block)) out.reliability = rel == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
  dds_durability_kind_t dur;
  if (dds_qget_durability(q, &dur)) {
    static const char* names[] = {"volatile", "transient_local", "transient", "persistent"};
    out.durability = names[dur];
  }
  dds_history_kind_t hist;
  int32_t depth;
  if (dds_qget_history(q, &hist, &depth))
    out.history = hist == DDS_HISTORY_KEEP_ALL ? "keep_all" : "keep_last " + std::to_string(depth);
  return out;
}

template <class Sample, class Fn>
void take_all(dds_entity_t reader, Fn&& on_sample) {
  constexpr int kBatch = 32;
  while (true) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      on_sample(*static_cast<const Sample*>(samples[i]), infos[i].instance_state == DDS_IST_ALIVE && infos[i].valid_data);
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

}  // namespace

std::string to_string(const dds_guid_t& guid) {
  std::string s;
  char buf[3];
  for (int i = 0; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", guid.v[i]);
    s += buf;
    if (i == 3 || i == 7 || i == 11) s += ':';
  }
  return s;
}

Graph::Graph(dds::Participant& participant) : participant_(participant) {
  dds_guid_t g;
  dds::check(dds_get_guid(participant.handle(), &g), "getting participant guid");
  own_guid_ = to_string(g);
  participant_reader_ = dds::check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                                   "creating DCPSParticipant reader");
  publication_reader_ = dds::check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                   "creating DCPSPublication reader");
  subscription_reader_ = dds::check(
      dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
      "creating DCPSSubscription reader");
}

Graph::~Graph() {
  dds_delete(participant_reader_);
  dds_delete(publication_reader_);
  dds_delete(subscription_reader_);
}

bool Graph::update() {
  bool changed = false;
  take_all<dds_builtintopic_participant_t>(participant_reader_, [&](const auto& p, bool alive) {
    changed = true;
    const std::string guid = to_string(p.key);
    if (!alive) {
      participants_.erase(guid);
      return;
    }
    ParticipantInfo info{guid, "", ""};
    char* name = nullptr;
    if (p.qos && dds_qget_entity_name(p.qos, &name) && name) {
      info.name = name;
      dds_free(name);
    }
    void* ud = nullptr;
    size_t sz = 0;
    if (p.qos && dds_qget_userdata(p.qos, &ud, &sz) && ud) {
      info.user_data.assign(static_cast<const char*>(ud), sz);
      dds_free(ud);
    }
    participants_[guid] = info;
  });
  auto on_endpoint = [&](bool is_writer) {
    return [&, is_writer](const dds_builtintopic_endpoint_t& e, bool alive) {
      changed = true;
      const std::string guid = to_string(e.key);
      if (!alive) {
        endpoints_.erase(guid);
        return;
      }
      EndpointInfo info;
      info.guid = guid;
      info.participant_guid = to_string(e.participant_key);
      info.topic = e.topic_name ? e.topic_name : "";
      info.type = e.type_name ? e.type_name : "";
      info.is_writer = is_writer;
      if (e.qos) info.qos = read_qos(e.qos);
      endpoints_[guid] = info;
    };
  };
  take_all<dds_builtintopic_endpoint_t>(publication_reader_, on_endpoint(true));
  take_all<dds_builtintopic_endpoint_t>(subscription_reader_, on_endpoint(false));
  return changed;
}

bool Graph::settle(std::chrono::milliseconds limit, std::chrono::milliseconds quiet) {
  const auto start = std::chrono::steady_clock::now();
  auto last_change = start;
  while (true) {
    const auto now = std::chrono::steady_clock::now();
    if (update()) last_change = now;
    if (!participants().empty() && now - last_change >= quiet) return true;
    if (now - start >= limit) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Graph::wait(std::chrono::milliseconds d) {
  const auto deadline = std::chrono::steady_clock::now() + d;
  do {
    update();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < deadline);
  update();
}

std::vector<ParticipantInfo> Graph::participants() const {
  std::vector<ParticipantInfo> out;
  for (const auto& [g, p] : participants_)
    if (g != own_guid_) out.push_back(p);
  return out;
}

std::vector<EndpointInfo> Graph::endpoints() const {
  std::vector<EndpointInfo> out;
  for (const auto& [g, e] : endpoints_) {
    if (e.participant_guid == own_guid_) continue;
    EndpointInfo info = e;
    if (auto p = participants_.find(e.participant_guid); p != participants_.end()) info.participant_name = p->second.name;
    out.push_back(info);
  }
  return out;
}

std::map<std::string, TopicInfo> Graph::topics() const {
  std::map<std::string, TopicInfo> out;
  for (const auto& e : endpoints()) {
    if (e.topic.rfind("DCPS", 0) == 0) continue;  // built-in topics
    TopicInfo& t = out[e.topic];
    t.name = e.topic;
    if (std::find(t.types.begin(), t.types.end(), e.type) == t.types.end()) t.types.push_back(e.type);
    (e.is_writer ? t.writers : t.readers).push_back(e);
  }
  return out;
}

dds_qos_t* matching_reader_qos(const Graph& g, const std::string& topic, int depth) {
  bool all_reliable = true, all_durable = true, any_writer = false;
  auto topics = g.topics();  // a copy: the loop below must not outlive it
  for (const auto& w : topics[topic].writers) {
    any_writer = true;
    all_reliable = all_reliable && w.qos.reliable();
    all_durable = all_durable && w.qos.transient_local();
  }
  dds_qos_t* q = dds_create_qos();
  // A reliable reader does not match a best-effort writer, nor a durable reader a
  // volatile one: ask for the most every writer offers.
  dds_qset_reliability(q, any_writer && all_reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, any_writer && all_durable ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace exg::graph
