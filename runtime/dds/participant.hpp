// A DDS domain participant. The domain comes from EXG_DOMAIN (default 0), and the
// Cyclone configuration from CYCLONEDDS_URI, which defaults to bringup/cyclonedds.xml
// (loopback, unicast discovery, many participants per domain), or with EXG_PEERS set
// to bringup/cyclonedds-net.xml and those peers (more than one computer). With
// EXG_SECURITY=DIR it joins with DDS Security, as enclave enclave_for(name) of the
// keystore DIR (`exg security`): its identity, and only the topics its permissions grant.
#pragma once
#include <string>

#include <dds/dds.h>

namespace exg::dds {

class Participant {
 public:
  // `name` shows up in discovery (`exg topic info`) as the participant's entity name.
  // @throws DdsError when DDS cannot create the participant; std::runtime_error naming
  // what is wrong with its enclave under EXG_SECURITY.
  explicit Participant(const std::string& name, int domain = domain_from_env());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return handle_; }
  int domain() const { return domain_; }
  const std::string& name() const { return name_; }
  // The DDS Security enclave it joined as; empty without EXG_SECURITY.
  const std::string& enclave() const { return enclave_; }

  // Finds or creates the topic `name` with type descriptor `desc`.
  dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* desc);

  // EXG_DOMAIN, or 0. @throws std::runtime_error when EXG_DOMAIN is not in [0, 232].
  static int domain_from_env();

 private:
  dds_entity_t handle_;
  int domain_;
  std::string name_;
  std::string enclave_;
};

// A participant's enclave under EXG_SECURITY: EXG_ENCLAVE when set, else the process's
// (set_process_enclave), else its name without the leading "exg/" (a container
// "exg/sim_container" is enclave "sim_container").
std::string enclave_for(const std::string& participant_name);
// Makes every participant of this process enclave `name` unless EXG_ENCLAVE says
// otherwise (the exg command line's: "cli").
void set_process_enclave(const std::string& name);

// This process's topics are not announced in discovery (DCPSTopic), whatever the
// configuration says; before its first participant. For a process that makes topics
// as discovery finds writers (the recorder): Cyclone 0.10 computes an announced
// topic's type information from the type library that discovery is filling at the
// same moment, and ASan caught it reading out of bounds there once
// (ddsi_type_pair_complete_info under dds_create_topic). Nothing needs a recorder's
// topics announced: DCPSTopic serves `exg topic hz|bw` on types exgrasp does not know.
void stop_announcing_topics();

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
