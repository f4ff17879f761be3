// An spdlog sink that publishes every log line of a component as a LogRecord on
// exg/log, the way ROS 2 nodes publish to /rosout: `exg topic echo exg/log`.
#pragma once
#include <memory>
#include <mutex>
#include <string>

#include <spdlog/sinks/base_sink.h>

#include "exg/msg/types.hpp"
#include "runtime/dds/writer.hpp"

namespace exg::component {

class DdsLogSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  DdsLogSink(dds::Participant& participant, std::string component);

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override;
  void flush_() override {}

 private:
  std::string component_;
  dds::Writer<exg::msg::LogRecord> writer_;
};

}  // namespace exg::component
