#include "runtime/bag/player.hpp"

#include <algorithm>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>

#include "exg/msg/type_registry.hpp"
#include "runtime/dds/error.hpp"
#include "runtime/dds/shared_memory.hpp"

namespace exg::bag {

namespace {

using namespace std::chrono;

// The QoS a recorded writer offered, from its channel's metadata.
dds_qos_t* recorded_qos(const std::map<std::string, std::string>& m) {
  dds_qos_t* q = dds_create_qos();
  const auto get = [&](const char* key, const char* fallback) {
    const auto it = m.find(key);
    return it == m.end() ? std::string(fallback) : it->second;
  };
  dds_qset_reliability(q, get("reliability", "reliable") == "reliable" ? DDS_RELIABILITY_RELIABLE
                                                                        : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, get("durability", "volatile") == "transient_local" ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                              : DDS_DURABILITY_VOLATILE);
  const std::string history = get("history", "keep_last 1");
  int depth = 1;
  if (history == "keep_all") {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    std::istringstream(history.substr(history.find(' ') + 1)) >> depth;
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, std::max(depth, 1));
  }
  return q;
}

// Cyclone 0.10 has no call that gives a topic's sertype (dds_get_entity_sertype came in
// 0.11), and a serialized sample can only be made with one. So one default sample is
// written and taken locally, on a partition of this process's own that no other
// participant joins, and the sertype it carries is kept.
const ddsi_sertype* sertype_of(dds_entity_t participant, dds_entity_t topic, const msg::TypeInfo& type) {
  dds_qos_t* q = dds_create_qos();
  const std::string partition = "exg.bag.play." + std::to_string(::getpid());
  const char* parts[] = {partition.c_str()};
  dds_qset_partition(q, 1, parts);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t pub = dds::check(dds_create_publisher(participant, q, nullptr), "creating a publisher");
  const dds_entity_t sub = dds::check(dds_create_subscriber(participant, q, nullptr), "creating a subscriber");
  dds_delete_qos(q);
  const ddsi_sertype* sertype = nullptr;
  try {
    const dds_entity_t reader = dds::check(dds_create_reader(sub, topic, nullptr, nullptr), "creating a reader");
    // Keep-all: shared memory (EXG_SHM) carries only keep-last writers, and this sample
    // must go the local way, in this process.
    dds_qos_t* wq = dds_create_qos();
    dds_qset_history(wq, DDS_HISTORY_KEEP_ALL, 0);
    const dds_entity_t writer = dds_create_writer(pub, topic, wq, nullptr);
    dds_delete_qos(wq);
    dds::check(writer, "creating a writer");
    dds::check(type.write_yaml(writer, YAML::Node()), "writing a default sample");
    ddsi_serdata* sample = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader, &sample, 1, &info, DDS_ANY_STATE) == 1) {
      sertype = ddsi_sertype_ref(sample->type);
      ddsi_serdata_unref(sample);
    }
  } catch (...) {
    dds_delete(pub);
    dds_delete(sub);
    throw;
  }
  dds_delete(pub);
  dds_delete(sub);
  if (!sertype) throw std::runtime_error(std::string("could not make serialized samples of ") + type.name);
  return sertype;
}

}  // namespace

Player::Player(dds::Participant& participant, McapReader& file, PlayOptions options,
               std::function<void(const std::string&)> warn)
    : participant_(participant), file_(file), options_(std::move(options)), warn_(std::move(warn)) {
  if (!(options_.rate > 0)) throw std::invalid_argument("the play rate must be above 0");
  bool any = false;
  file_.read([&](const McapMessage& m) {
    if (!any || m.log_time < first_time_) first_time_ = m.log_time;
    if (!any || m.log_time > last_time_) last_time_ = m.log_time;
    any = true;
    return true;
  });
  first_time_ += static_cast<uint64_t>(options_.start_offset_s * 1e9);
  try {
    open_channels();
  } catch (...) {
    close_channels();  // a constructor that throws runs no destructor
    throw;
  }
}

void Player::open_channels() {
  for (const auto& [id, ch] : file_.channels()) {
    if (!options_.topics.empty() &&
        std::find(options_.topics.begin(), options_.topics.end(), ch.topic) == options_.topics.end())
      continue;
    const auto schema = file_.schemas().find(ch.schema_id);
    const std::string type_name = schema == file_.schemas().end() ? "" : schema->second.name;
    const msg::TypeInfo* type = msg::find_type(type_name);
    if (ch.message_encoding != "cdr" || !type) {
      warn_("not playing '" + ch.topic + "': " +
            (ch.message_encoding != "cdr" ? "its messages are " + ch.message_encoding + ", not cdr"
                                          : "its type '" + type_name + "' is not an exgrasp type"));
      continue;
    }
    const dds_entity_t topic = participant_.topic(ch.topic, type->descriptor);
    Channel c{ch.topic, 0, sertype_of(participant_.handle(), topic, *type)};
    dds_qos_t* q = recorded_qos(ch.metadata);
    dds::keep_keyed_writer_off_shared_memory(q, type->descriptor);
    c.writer = dds_create_writer(participant_.handle(), topic, q, nullptr);
    dds_delete_qos(q);
    if (c.writer < 0) {
      ddsi_sertype_unref(const_cast<ddsi_sertype*>(c.sertype));
      dds::check(c.writer, "creating a writer on '" + ch.topic + "'");
    }
    channels_.emplace(id, c);
  }
  for (const auto& t : options_.topics)
    if (std::none_of(channels_.begin(), channels_.end(), [&](const auto& c) { return c.second.topic == t; }))
      warn_("'" + t + "' is not in the recording (see `exg bag info`)");
}

void Player::close_channels() {
  // Reliable data reaches its readers before the writers go: 2 s for all of them.
  const dds_time_t deadline = dds_time() + DDS_SECS(2);
  for (auto& [id, c] : channels_) dds_wait_for_acks(c.writer, std::max<dds_duration_t>(0, deadline - dds_time()));
  for (auto& [id, c] : channels_) {
    dds_delete(c.writer);
    ddsi_sertype_unref(const_cast<ddsi_sertype*>(c.sertype));
  }
  channels_.clear();
}

Player::~Player() { close_channels(); }

std::vector<std::string> Player::topics() const {
  std::vector<std::string> out;
  for (const auto& [id, c] : channels_) out.push_back(c.topic);
  return out;
}

void Player::wait_for_readers() const {
  const auto deadline = steady_clock::now() + options_.wait_for_readers;
  for (const auto& [id, c] : channels_) {
    dds_publication_matched_status_t st{};
    while (dds_get_publication_matched_status(c.writer, &st) == DDS_RETCODE_OK && st.current_count == 0 &&
           steady_clock::now() < deadline)
      std::this_thread::sleep_for(milliseconds(10));
  }
}

std::size_t Player::play(const std::function<bool()>& stop) {
  wait_for_readers();
  const auto start = steady_clock::now();
  std::size_t published = 0;
  file_.read([&](const McapMessage& m) {
    const auto it = channels_.find(m.channel_id);
    if (it == channels_.end() || m.log_time < first_time_) return true;
    const auto due = start + duration_cast<steady_clock::duration>(
                                 nanoseconds(static_cast<int64_t>((m.log_time - first_time_) / options_.rate)));
    while (steady_clock::now() < due) {
      if (stop()) return false;
      std::this_thread::sleep_until(std::min(due, steady_clock::now() + milliseconds(50)));
    }
    if (stop()) return false;
    ddsrt_iovec_t iov;
    iov.iov_base = const_cast<char*>(m.data.data());
    iov.iov_len = static_cast<ddsrt_iov_len_t>(m.data.size());
    ddsi_serdata* sample = ddsi_serdata_from_ser_iov(it->second.sertype, SDK_DATA, 1, &iov, m.data.size());
    if (!sample) {
      warn_("skipping message " + std::to_string(m.sequence) + " on '" + it->second.topic +
            "': its bytes are not valid CDR of its type");
      return true;
    }
    if (!dds::attach_shared_memory_copy(it->second.writer, sample,
                                        reinterpret_cast<const uint8_t*>(m.data.data()), m.data.size()))
      warn_("message " + std::to_string(m.sequence) + " on '" + it->second.topic +
            "' goes to no shared-memory reader: iox-roudi had no chunk to lend (see bringup/roudi.toml)");
    // A subscriber too slow for a reliable writer times it out: say so and go on.
    if (const dds_return_t rc = dds_writecdr(it->second.writer, sample); rc != DDS_RETCODE_OK) {
      warn_("message " + std::to_string(m.sequence) + " on '" + it->second.topic + "' was not published: " +
            dds_strretcode(rc));
      return true;
    }
    ++published;
    return true;
  });
  return published;
}

}  // namespace exg::bag
