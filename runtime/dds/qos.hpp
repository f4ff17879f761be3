// QoS profiles by intent, as in DESIGN.md:
//   sensor  — best effort, volatile, keep last 1: fresh data matters, old data does not
//   state   — reliable, transient local, keep last 1: late joiners get the current value
//   command — reliable, volatile, keep all: every request arrives once
#pragma once
#include <optional>
#include <string_view>

#include <dds/dds.h>

namespace exg::dds {

enum class QosProfile { sensor, state, command };

std::string_view to_string(QosProfile p);
std::optional<QosProfile> qos_profile_from_string(std::string_view s);

// Owns a dds_qos_t.
class Qos {
 public:
  Qos();
  explicit Qos(QosProfile profile);
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace exg::dds
