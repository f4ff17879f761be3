#include "runtime/dds/qos.hpp"

#include <stdexcept>

namespace exg::dds {

std::string_view to_string(QosProfile p) {
  switch (p) {
    case QosProfile::sensor: return "sensor";
    case QosProfile::state: return "state";
    case QosProfile::command: return "command";
  }
  return "?";
}

std::optional<QosProfile> qos_profile_from_string(std::string_view s) {
  if (s == "sensor") return QosProfile::sensor;
  if (s == "state") return QosProfile::state;
  if (s == "command") return QosProfile::command;
  return std::nullopt;
}

Qos::Qos() : qos_(dds_create_qos()) {
  if (!qos_) throw std::bad_alloc();
}

Qos::Qos(QosProfile profile) : Qos() {
  switch (profile) {
    case QosProfile::sensor:
      dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosProfile::state:
      dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosProfile::command:
      dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
      break;
  }
}

Qos::~Qos() { dds_delete_qos(qos_); }

}  // namespace exg::dds
