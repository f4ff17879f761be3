#include "runtime/bag/recorder.hpp"

#include <algorithm>

#include <dds/ddsi/ddsi_serdata.h>

#include "exg/msg/type_registry.hpp"
#include "runtime/dds/error.hpp"

namespace exg::bag {

Recorder::Recorder(dds::Participant& participant, McapWriter& out, RecordOptions options,
                   std::function<void(const std::string&)> warn)
    : participant_(participant), out_(out), options_(std::move(options)), warn_(std::move(warn)),
      graph_(participant) {
  waitset_ = dds::check(dds_create_waitset(participant_.handle()), "creating the recorder's waitset");
}

Recorder::~Recorder() {
  dds_delete(waitset_);
  for (auto& [topic, channel] : channels_) {
    dds_delete(channel.reader);
    dds_delete(channel.topic);
  }
}

void Recorder::subscribe_new_topics() {
  graph_.update();
  for (const auto& [name, topic] : graph_.topics()) {
    if (channels_.count(name) || skipped_.count(name) || topic.writers.empty()) continue;
    if (!options_.all &&
        std::find(options_.topics.begin(), options_.topics.end(), name) == options_.topics.end())
      continue;
    const std::string type_name = topic.writers.front().type;
    const msg::TypeInfo* type = msg::find_type(type_name);
    if (!type) {
      skipped_.insert(name);
      warn_("not recording '" + name + "': its type " + type_name + " is not an exgrasp type, so there is no IDL for it");
      continue;
    }
    auto schema = schemas_.find(type_name);
    if (schema == schemas_.end()) schema = schemas_.emplace(type_name, out_.add_schema(type_name, "omgidl", type->idl)).first;
    // The first writer's QoS, which `exg bag play` offers again.
    const graph::EndpointQos& qos = topic.writers.front().qos;
    std::map<std::string, std::string> metadata{
        {"reliability", qos.reliability}, {"durability", qos.durability}, {"history", qos.history}};
    if (name == kGroundTruthTopic) metadata["ground_truth"] = "true";

    Channel channel;
    channel.topic = participant_.topic(name, type->descriptor);
    dds_qos_t* rq = graph::matching_reader_qos(graph_, name, options_.depth);
    channel.reader = dds_create_reader(participant_.handle(), channel.topic, rq, nullptr);
    dds_delete_qos(rq);
    if (channel.reader < 0) dds_delete(channel.topic);
    dds::check(channel.reader, "creating a reader on '" + name + "'");
    const dds_entity_t cond = dds::check(dds_create_readcondition(channel.reader, DDS_ANY_STATE), "creating a read condition");
    dds::check(dds_waitset_attach(waitset_, cond, 0), "attaching a read condition");
    channel.id = out_.add_channel(schema->second, name, "cdr", metadata);
    channels_.emplace(name, channel);
  }
}

std::size_t Recorder::write_available(Channel& channel) {
  constexpr int kBatch = 64;
  std::size_t written = 0;
  while (true) {
    ddsi_serdata* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_takecdr(channel.reader, samples, kBatch, infos, DDS_ANY_STATE);
    if (n < 0) throw dds::DdsError("taking serialized samples", n);
    const auto log_time = static_cast<uint64_t>(dds_time());
    dds_return_t i = 0;
    try {
      for (; i < n; ++i) {
        if (infos[i].valid_data) {
          // The bytes as received, the encapsulation header first.
          buffer_.resize(ddsi_serdata_size(samples[i]));
          ddsi_serdata_to_ser(samples[i], 0, buffer_.size(), buffer_.data());
          out_.write(channel.id, channel.sequence++, log_time, static_cast<uint64_t>(infos[i].source_timestamp), buffer_);
          ++written;
        }
        ddsi_serdata_unref(samples[i]);
      }
    } catch (...) {
      for (; i < n; ++i) ddsi_serdata_unref(samples[i]);
      throw;
    }
    if (n < kBatch) return written;
  }
}

std::size_t Recorder::spin_once(std::chrono::milliseconds wait) {
  subscribe_new_topics();
  dds_waitset_wait(waitset_, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
  std::size_t written = 0;
  for (auto& [topic, channel] : channels_) written += write_available(channel);
  if (const auto now = std::chrono::steady_clock::now(); now >= next_flush_) {
    out_.flush();
    next_flush_ = now + kFlushEvery;
  }
  return written;
}

bool Recorder::matched() const {
  const auto topics = graph_.topics();
  for (const auto& [name, channel] : channels_) {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(channel.reader, &st);
    const auto it = topics.find(name);
    if (it != topics.end() && st.current_count < it->second.writers.size()) return false;
  }
  return true;
}

std::vector<std::string> Recorder::recording() const {
  std::vector<std::string> out;
  for (const auto& [topic, channel] : channels_) out.push_back(topic);
  return out;
}

std::vector<std::string> Recorder::missing() const {
  std::vector<std::string> out;
  for (const auto& t : options_.topics)
    if (!channels_.count(t) && !skipped_.count(t)) out.push_back(t);
  return out;
}

BackgroundRecording::BackgroundRecording(dds::Participant& participant, const std::string& path,
                                         std::function<void(const std::string&)> warn, std::chrono::milliseconds settle)
    : file_(path), recorder_(participant, file_, RecordOptions{.all = true}, std::move(warn)) {
  const auto deadline = std::chrono::steady_clock::now() + settle;
  do {
    recorder_.spin_once(std::chrono::milliseconds(20));
  } while (!(recorder_.matched() && !recorder_.recording().empty()) && std::chrono::steady_clock::now() < deadline);
  thread_ = std::thread([this] {
    try {
      while (!stop_) recorder_.spin_once(std::chrono::milliseconds(50));
      recorder_.spin_once(std::chrono::milliseconds(0));  // what arrived as it was told to stop
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  });
}

std::string BackgroundRecording::finish() {
  if (finished_) return error_;
  finished_ = true;
  stop_ = true;
  thread_.join();
  try {
    file_.close();
  } catch (const std::exception& e) {
    if (error_.empty()) error_ = e.what();
  }
  return error_;
}

BackgroundRecording::~BackgroundRecording() { finish(); }

}  // namespace exg::bag
