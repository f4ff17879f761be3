// The two XML documents of DDS Security's built-in access control, as the OMG
// specification (DDS Security 1.1, 9.4.1) lays them out: the governance, one for the
// domain, and an enclave's permissions. exg::security signs both (S/MIME) with the
// permissions CA; Cyclone's access-control plugin reads them.
#pragma once
#include <ctime>
#include <set>
#include <string>

namespace exg::security {

// What a participant may do: topic names or fnmatch patterns ('*' matches '/' too).
struct Grants {
  std::set<std::string> publish;
  std::set<std::string> subscribe;
};

// Every domain: no participant without an identity joins (allow_unauthenticated
// false, join access control on), discovery, liveliness and every topic's data
// encrypted, each topic's readers and writers checked against their permissions. ROS
// 2's `ros2 security` governance, the defaults a ROS 2 user knows.
std::string governance_xml();

// The permissions of the identity `subject` (as its certificate names it, "CN=sim"),
// valid from `not_before` to `not_after`: `grants` on every domain, everything else
// denied.
std::string permissions_xml(const std::string& grant_name, const std::string& subject, const Grants& grants,
                            std::time_t not_before, std::time_t not_after);

}  // namespace exg::security
