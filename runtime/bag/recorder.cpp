#include "runtime/bag/recorder.hpp"

#include <algorithm>

#include "exg/msg/type_registry.hpp"
#include "runtime/dds/error.hpp"

namespace exg::bag {

Recorder::Recorder(dds::Participant& participant, McapWriter& out, RecordOptions options,
                   std::function<void(const std::string&)> warn)
    : out_(out),
      options_(std::move(options)),
      tap_(
          participant,
          [this](const std::string& topic) {
            return options_.all || std::find(options_.topics.begin(), options_.topics.end(), topic) != options_.topics.end();
          },
          options_.depth, std::move(warn)) {}

Recorder::~Recorder() = default;

void Recorder::subscribe_new_topics() {
  for (const graph::TappedTopic* topic : tap_.subscribe_new()) {
    const std::string& type_name = topic->type->name;
    auto schema = schemas_.find(type_name);
    if (schema == schemas_.end())
      schema = schemas_.emplace(type_name, out_.add_schema(type_name, "omgidl", topic->type->idl)).first;
    // The first writer's QoS, which `exg bag play` offers again.
    std::map<std::string, std::string> metadata{
        {"reliability", topic->qos.reliability}, {"durability", topic->qos.durability}, {"history", topic->qos.history}};
    if (topic->name == kGroundTruthTopic) metadata["ground_truth"] = "true";
    channels_[topic->name].id = out_.add_channel(schema->second, topic->name, "cdr", metadata);
  }
}

std::size_t Recorder::spin_once(std::chrono::milliseconds wait) {
  subscribe_new_topics();
  tap_.wait(wait);
  const std::size_t written = tap_.take([&](const graph::TappedTopic& topic, std::string_view cdr, int64_t published) {
    Channel& channel = channels_.at(topic.name);
    out_.write(channel.id, channel.sequence++, static_cast<uint64_t>(dds_time()), static_cast<uint64_t>(published), cdr);
  });
  if (const auto now = std::chrono::steady_clock::now(); now >= next_flush_) {
    out_.flush();
    next_flush_ = now + kFlushEvery;
  }
  return written;
}

bool Recorder::matched() const { return tap_.matched(); }

std::vector<std::string> Recorder::recording() const { return tap_.topics(); }

uint32_t Recorder::messages_on(const std::string& topic) const {
  const auto channel = channels_.find(topic);
  return channel == channels_.end() ? 0 : channel->second.sequence;
}

std::vector<std::string> Recorder::missing() const {
  std::vector<std::string> out;
  for (const auto& t : options_.topics)
    if (!channels_.count(t) && !tap_.skipped(t)) out.push_back(t);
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
      const auto last_deadline = std::chrono::steady_clock::now() + last_limit_;
      while (!last_topic_.empty() && recorder_.messages_on(last_topic_) == 0 && std::chrono::steady_clock::now() < last_deadline)
        recorder_.spin_once(std::chrono::milliseconds(20));
      recorder_.spin_once(std::chrono::milliseconds(0));  // what arrived as it was told to stop
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  });
}

std::string BackgroundRecording::finish_after(const std::string& last_topic, std::chrono::milliseconds limit) {
  if (!finished_ && !stop_) {
    last_topic_ = last_topic;
    last_limit_ = limit;
  }
  return finish();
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
