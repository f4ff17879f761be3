// Plays an MCAP recording back onto DDS: each channel's topic with its recorded type
// and QoS, each message's CDR bytes written as they were recorded (no re-serialising),
// at the recorded timing scaled by a rate. The sim clock is one of the recorded topics,
// so components that follow exg/sim/clock see the recorded time.
#pragma once
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "runtime/bag/mcap_reader.hpp"
#include "runtime/dds/participant.hpp"

struct ddsi_sertype;

namespace exg::bag {

struct PlayOptions {
  double rate = 1.0;                // 2: twice as fast
  std::vector<std::string> topics;  // empty: every channel
  double start_offset_s = 0;        // skip this much of the recording's start
  // How long to wait for every topic to have a subscriber before the first message.
  std::chrono::milliseconds wait_for_readers{1000};
};

class Player {
 public:
  // Reads the file once to create a writer per channel. Channels that cannot be played
  // (not CDR, a type exgrasp does not know) are left out with a warning.
  Player(dds::Participant& participant, McapReader& file, PlayOptions options,
         std::function<void(const std::string&)> warn);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  // Publishes the recording once, in order and in time; stops early when `stop` says
  // so. Returns the messages published.
  std::size_t play(const std::function<bool()>& stop);
  // The topics it plays, and the recording's span (ns) from the start offset on.
  std::vector<std::string> topics() const;
  uint64_t duration_ns() const { return last_time_ > first_time_ ? last_time_ - first_time_ : 0; }

 private:
  struct Channel {
    std::string topic;
    dds_entity_t writer = 0;
    const ddsi_sertype* sertype = nullptr;
  };
  void open_channels();
  void close_channels();
  void wait_for_readers() const;

  dds::Participant& participant_;
  McapReader& file_;
  PlayOptions options_;
  std::function<void(const std::string&)> warn_;
  std::map<uint16_t, Channel> channels_;  // by MCAP channel id
  uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace exg::bag
