#include "runtime/component/log_sink.hpp"

namespace exg::component {

DdsLogSink::DdsLogSink(dds::Participant& participant, std::string component)
    : component_(std::move(component)), writer_(participant, "exg/log", dds::QosProfile::sensor) {}

void DdsLogSink::sink_it_(const spdlog::details::log_msg& msg) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(msg.time.time_since_epoch()).count();
  exg::msg::LogRecord r;
  r.stamp = {static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
  r.component = component_;
  r.level = static_cast<int32_t>(msg.level);
  r.message.assign(msg.payload.begin(), msg.payload.end());
  try {
    writer_.write(r);
  } catch (const std::exception&) {
    // Logging must never take a component down; the console sink still has the line.
  }
}

}  // namespace exg::component
