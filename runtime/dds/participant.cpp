#include "runtime/dds/participant.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <unistd.h>

#include "runtime/dds/error.hpp"
#include "runtime/dds/qos.hpp"
#include "runtime/dds/shared_memory.hpp"
#include "runtime/security/keystore.hpp"

namespace exg::dds {

namespace {

// A name or address put inside an XML attribute as it is.
std::string checked_word(const std::string& w, const std::string& what) {
  if (w.empty()) throw std::runtime_error(what + " is empty");
  if (w.find_first_of("<>&\"' \t") != std::string::npos)
    throw std::runtime_error(what + " '" + w + "' holds a character an address or interface name cannot");
  return w;
}

std::string& process_enclave() {
  static std::string name;
  return name;
}

}  // namespace

void set_process_enclave(const std::string& name) { process_enclave() = name; }

std::string enclave_for(const std::string& participant_name) {
  if (const char* e = std::getenv("EXG_ENCLAVE"); e && *e) return e;
  if (!process_enclave().empty()) return process_enclave();
  return participant_name.rfind("exg/", 0) == 0 ? participant_name.substr(4) : participant_name;
}

std::string network_config_uri(const std::string& peers, const std::string& interface) {
  std::string fragment;
  if (!interface.empty())
    fragment += "<General><Interfaces><NetworkInterface name=\"" + checked_word(interface, "EXG_INTERFACE") +
                "\"/></Interfaces></General>";
  fragment += "<Discovery><Peers>";
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = peers.find(',', begin);
    std::string peer = peers.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    peer.erase(0, peer.find_first_not_of(" \t"));  // "a, b" as "a,b"
    peer.erase(peer.find_last_not_of(" \t") + 1);
    fragment += "<Peer address=\"" + checked_word(peer, "a peer in EXG_PEERS ('" + peers + "')") + "\"/>";
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  fragment += "</Peers></Discovery>";
  return "file://" EXG_SOURCE_DIR "/bringup/cyclonedds-net.xml," + fragment;
}

namespace {

void choose_dds_config() {
  const char* peers = std::getenv("EXG_PEERS");
  const char* interface = std::getenv("EXG_INTERFACE");
  if (const char* uri = std::getenv("CYCLONEDDS_URI")) {
    // The user's configuration wins; a process set up for another host would then not
    // find it, so say once why (a CYCLONEDDS_URI left over from a ROS 2 shell, say).
    static bool warned = false;
    if (peers && *peers && !warned && std::string(uri).find("<Peer address") == std::string::npos) {
      warned = true;
      std::fprintf(stderr, "warning: EXG_PEERS is set but CYCLONEDDS_URI (%s) decides the DDS configuration; "
                           "unset CYCLONEDDS_URI to use bringup/cyclonedds-net.xml with those peers\n", uri);
    }
    return;
  }
  if (peers && *peers)
    setenv("CYCLONEDDS_URI", network_config_uri(peers, interface ? interface : "").c_str(), /*overwrite=*/0);
  else
    setenv("CYCLONEDDS_URI", "file://" EXG_SOURCE_DIR "/bringup/cyclonedds.xml", /*overwrite=*/0);
}

bool g_announce_topics = true;

}  // namespace

void stop_announcing_topics() { g_announce_topics = false; }

void ensure_dds_config() {
  choose_dds_config();
  // Cyclone 0.10 aborts creating a topic when topics are announced in discovery
  // (DCPSTopic, which bringup/cyclonedds.xml turns on) and the participant is secure:
  // under DDS Security they are not announced, whoever chose the configuration.
  static const std::string kNoTopicDiscovery =
      "<Discovery><EnableTopicDiscoveryEndpoints>false</EnableTopicDiscoveryEndpoints></Discovery>";
  const char* keystore = std::getenv("EXG_SECURITY");
  const std::string uri = std::getenv("CYCLONEDDS_URI");
  if (((keystore && *keystore) || !g_announce_topics) && uri.find(kNoTopicDiscovery) == std::string::npos)
    setenv("CYCLONEDDS_URI", (uri + "," + kNoTopicDiscovery).c_str(), /*overwrite=*/1);
  // EXG_SHM=1: Cyclone's iceoryx transport on top of whichever configuration is in
  // force, decided once a process, when iox-roudi runs (Cyclone would wait for one forever).
  apply_shared_memory();
}

int Participant::domain_from_env() {
  const char* env = std::getenv("EXG_DOMAIN");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long d = std::strtol(env, &end, 10);
  if (*end != '\0' || d < 0 || d > 232)
    throw std::runtime_error(std::string("EXG_DOMAIN='") + env + "' is not a DDS domain id in [0, 232]");
  return static_cast<int>(d);
}

Participant::Participant(const std::string& name, int domain) : domain_(domain), name_(name) {
  ensure_dds_config();
  Qos qos;
  dds_qset_entity_name(qos.get(), name.c_str());
  const std::string user_data = "pid=" + std::to_string(getpid()) + ";name=" + name;
  dds_qset_userdata(qos.get(), user_data.data(), user_data.size());
  std::string secured;
  if (const char* keystore = std::getenv("EXG_SECURITY"); keystore && *keystore) {
    // Checked here first: Cyclone's refusal of a bad identity says little outside its trace.
    const std::string enclave = enclave_for(name);
    if (domain > 230)  // Cyclone's permissions parser refuses a domain id past 230
      throw std::runtime_error("EXG_SECURITY: DDS Security works on domains 0-230, not " + std::to_string(domain));
    if (const std::string why = security::enclave_problem(keystore, enclave, std::time(nullptr)); !why.empty())
      throw std::runtime_error("EXG_SECURITY: " + why);
    for (const auto& [key, value] : security::participant_properties(keystore, enclave))
      dds_qset_prop(qos.get(), key.c_str(), value.c_str());
    secured = " with DDS Security as enclave '" + enclave + "' of keystore " + keystore;
    enclave_ = enclave;
  }
  handle_ = check(dds_create_participant(static_cast<dds_domainid_t>(domain), qos.get(), nullptr),
                  "creating DDS participant '" + name + "' in domain " + std::to_string(domain) + secured);
}

Participant::~Participant() { dds_delete(handle_); }

dds_entity_t Participant::topic(const std::string& name, const dds_topic_descriptor_t* desc) {
  return check(dds_create_topic(handle_, desc, name.c_str(), nullptr, nullptr),
               "creating topic '" + name + "' of type " + desc->m_typename);
}

}  // namespace exg::dds
