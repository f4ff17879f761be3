#include "runtime/security/documents.hpp"

#include <stdexcept>

namespace exg::security {

namespace {

constexpr const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/%s\">\n";

// Every DDS domain id Cyclone's access-control parser accepts (0-230; DDS itself goes to 232).
constexpr const char* kDomains = "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

std::string header(const std::string& schema) {
  std::string h = kHeader;
  h.replace(h.find("%s"), 2, schema);
  return h;
}

// Topic names are letters, digits, '_' and '/', patterns add '*' and '?': nothing XML escapes.
const std::string& checked(const std::string& topic) {
  if (topic.empty() || topic.find_first_of("<>&\"'") != std::string::npos)
    throw std::invalid_argument("'" + topic + "' cannot be a topic name in a permissions document");
  return topic;
}

std::string xml_time(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string topics(const std::set<std::string>& names) {
  std::string s = "<topics>";
  for (const auto& n : names) s += "<topic>" + checked(n) + "</topic>";
  return s + "</topics>";
}

}  // namespace

std::string governance_xml() {
  return header("omg_shared_ca_governance.xsd") +
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + std::string(kDomains) + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& grant_name, const std::string& subject, const Grants& grants,
                            std::time_t not_before, std::time_t not_after) {
  std::string rule = std::string("        ") + kDomains + "\n";
  if (!grants.publish.empty()) rule += "        <publish>" + topics(grants.publish) + "</publish>\n";
  if (!grants.subscribe.empty()) rule += "        <subscribe>" + topics(grants.subscribe) + "</subscribe>\n";
  return header("omg_shared_ca_permissions.xsd") +
         "  <permissions>\n"
         "    <grant name=\"" + checked(grant_name) + "\">\n"
         "      <subject_name>" + checked(subject) + "</subject_name>\n"
         "      <validity><not_before>" + xml_time(not_before) + "</not_before><not_after>" + xml_time(not_after) +
         "</not_after></validity>\n"
         "      <allow_rule>\n" + rule +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace exg::security
