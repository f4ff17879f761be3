// Records DDS topics into an MCAP file: each channel's schema is its type's IDL
// (encoding "omgidl"), each message the CDR bytes as they came off the wire (encoding
// "cdr", with their 4-byte encapsulation header, as rosbag2 and Foxglove expect). Topics
// are subscribed to as discovery finds them (graph::TopicTap); a topic of a type
// exgrasp does not know is skipped with a warning.
#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "runtime/bag/mcap_writer.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/graph/topic_tap.hpp"

namespace exg::bag {

// The topic the simulator publishes the object's true state on: recorded on a channel
// marked as ground truth (metadata ground_truth: "true"), for the evaluator's eyes only.
inline constexpr const char* kGroundTruthTopic = "exg/sim/ground_truth";

struct RecordOptions {
  bool all = false;                 // every topic discovery finds
  std::vector<std::string> topics;  // or these
  int depth = 1000;                 // readers' history: samples that may wait to be written
};

class Recorder {
 public:
  // Writes to `out`; warnings (skipped topics) go to `warn`.
  Recorder(dds::Participant& participant, McapWriter& out, RecordOptions options,
           std::function<void(const std::string&)> warn);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Subscribes to topics discovery found since the last call, waits up to `wait` for
  // samples and writes every one that arrived; at least once a second it writes the
  // open chunk to the file, so a recorder killed loses at most that. Returns the
  // messages written.
  std::size_t spin_once(std::chrono::milliseconds wait);
  // True when every writer discovery knows on a recorded topic is matched: from then
  // on nothing they write is missed.
  bool matched() const;
  // Topics being recorded, and requested topics not seen yet.
  std::vector<std::string> recording() const;
  std::vector<std::string> missing() const;
  // Messages written on `topic` so far.
  uint32_t messages_on(const std::string& topic) const;

 private:
  struct Channel {
    uint16_t id = 0;
    uint32_t sequence = 0;
  };
  void subscribe_new_topics();

  static constexpr std::chrono::seconds kFlushEvery{1};

  McapWriter& out_;
  RecordOptions options_;
  graph::TopicTap tap_;
  std::chrono::steady_clock::time_point next_flush_ = std::chrono::steady_clock::now() + kFlushEvery;
  std::map<std::string, Channel> channels_;  // by topic
  std::map<std::string, uint16_t> schemas_;  // by type name
};

// Every topic recorded into `path` on a thread of its own, from construction (which
// returns once the topics already there are matched, or after `settle`) until
// destruction (which closes the file). `exg eval --record` keeps one per episode.
class BackgroundRecording {
 public:
  BackgroundRecording(dds::Participant& participant, const std::string& path,
                      std::function<void(const std::string&)> warn,
                      std::chrono::milliseconds settle = std::chrono::seconds(5));
  ~BackgroundRecording();  // finish()
  BackgroundRecording(const BackgroundRecording&) = delete;
  BackgroundRecording& operator=(const BackgroundRecording&) = delete;

  // Stops recording and closes the file; why it failed ("" when it did not: a full
  // disk, say, ends the recording, never the caller). Later calls return the same.
  std::string finish();
  // The same, once a message on `last_topic` is in or `limit` has passed: a reply
  // the caller has had reaches this recording's own participant a moment later.
  std::string finish_after(const std::string& last_topic, std::chrono::milliseconds limit);

 private:
  McapWriter file_;
  Recorder recorder_;
  std::atomic<bool> stop_{false};
  std::string last_topic_;                  // set before stop_, read by the thread after
  std::chrono::milliseconds last_limit_{0};
  std::string error_;  // written by the thread until it is joined
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace exg::bag
