#include "runtime/dds/participant.hpp"

#include <cstdlib>
#include <stdexcept>
#include <unistd.h>

#include "runtime/dds/error.hpp"
#include "runtime/dds/qos.hpp"

namespace exg::dds {

void ensure_dds_config() {
  setenv("CYCLONEDDS_URI", "file://" EXG_SOURCE_DIR "/bringup/cyclonedds.xml", /*overwrite=*/0);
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
  handle_ = check(dds_create_participant(static_cast<dds_domainid_t>(domain), qos.get(), nullptr),
                  "creating DDS participant '" + name + "' in domain " + std::to_string(domain));
}

Participant::~Participant() { dds_delete(handle_); }

dds_entity_t Participant::topic(const std::string& name, const dds_topic_descriptor_t* desc) {
  return check(dds_create_topic(handle_, desc, name.c_str(), nullptr, nullptr),
               "creating topic '" + name + "' of type " + desc->m_typename);
}

}  // namespace exg::dds
