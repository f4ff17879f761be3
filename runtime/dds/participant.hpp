// A DDS domain participant. The domain comes from EXG_DOMAIN (default 0), and the
// Cyclone configuration from CYCLONEDDS_URI, which defaults to bringup/cyclonedds.xml
// (loopback, unicast discovery, many participants per domain).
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

// Sets CYCLONEDDS_URI to the bundled bringup/cyclonedds.xml unless the user set it.
void ensure_dds_config();

}  // namespace exg::dds
