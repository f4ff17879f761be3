// A DDS domain participant. The domain comes from EXG_DOMAIN (default 0), and the
// Cyclone configuration from CYCLONEDDS_URI, which defaults to bringup/cyclonedds.xml
// (loopback, unicast discovery, many participants per domain), or with EXG_PEERS set
// to bringup/cyclonedds-net.xml and those peers (more than one computer).
#pragma once
#include <string>

#include <dds/dds.h>

namespace exg::dds {

class Participant {
 public:
  // `name` shows up in discovery (`exg topic info`) as the participant's entity name.
  // @throws DdsError when DDS cannot create the participant.
  explicit Participant(const std::string& name, int domain = domain_from_env());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return handle_; }
  int domain() const { return domain_; }
  const std::string& name() const { return name_; }

  // Finds or creates the topic `name` with type descriptor `desc`.
  dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* desc);

  // EXG_DOMAIN, or 0. @throws std::runtime_error when EXG_DOMAIN is not in [0, 232].
  static int domain_from_env();

 private:
  dds_entity_t handle_;
  int domain_;
  std::string name_;
};

// Sets CYCLONEDDS_URI unless the user set it: to network_config_uri(EXG_PEERS,
// EXG_INTERFACE) when EXG_PEERS is set, else to the bundled bringup/cyclonedds.xml.
// @throws std::runtime_error for an EXG_PEERS or EXG_INTERFACE that cannot be used.
void ensure_dds_config();

// bringup/cyclonedds-net.xml with unicast discovery to `peers` (addresses or host
// names, comma-separated: every host of the cell, this one included) on `interface`
// (empty: Cyclone's choice), as a CYCLONEDDS_URI (a file and an XML fragment).
// @throws std::runtime_error for an empty list, an empty entry, or characters XML
// would need escaped.
std::string network_config_uri(const std::string& peers, const std::string& interface);

}  // namespace exg::dds
