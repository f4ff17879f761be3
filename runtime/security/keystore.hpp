// A DDS Security keystore, laid out as ROS 2's `ros2 security` lays one out:
//   DIR/public/identity_ca.cert.pem      the CA that vouches for who a participant is
//   DIR/public/permissions_ca.cert.pem   the CA that signs governance and permissions
//   DIR/private/{identity,permissions}_ca.key.pem   (mode 0600)
//   DIR/enclaves/governance.xml, governance.p7s      the domain's rules, signed
//   DIR/enclaves/NAME/cert.pem, key.pem              NAME's identity (CN=NAME)
//   DIR/enclaves/NAME/permissions.xml, permissions.p7s   what NAME may publish and subscribe
// Keys are EC P-256 and signatures ECDSA with SHA-256 (Cyclone's plugins take both);
// documents are signed S/MIME (PKCS#7, detached, text), as `openssl smime -sign -text`
// signs them. Everything is made with libcrypto.
#pragma once
#include <ctime>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "runtime/security/documents.hpp"

namespace exg::security {

struct Validity {
  std::time_t not_before;
  std::time_t not_after;
};

// From `from` (an hour ago when 0) for `days` days.
Validity validity_for(int days, std::time_t from = 0);

// Creates the two CAs and the signed governance in `dir` (made if missing).
// @throws std::runtime_error when `dir` already holds a keystore or a file cannot be written.
void create_keystore(const std::filesystem::path& dir, const Validity& validity);

// Creates (or replaces) enclave `name` in the keystore at `dir`: an identity
// certificate signed by the identity CA and permissions signed by the permissions CA.
// `name` is letters, digits, '_', '-' and '/' (a nested enclave: "robot1/talker").
// @throws std::runtime_error when `dir` is no keystore or `name` cannot be an enclave.
void create_enclave(const std::filesystem::path& dir, const std::string& name, const Grants& grants,
                    const Validity& validity);

// Why Cyclone would refuse enclave `name` of the keystore at `dir` at time `now`, in
// words a user can act on (missing files, an expired or not yet valid certificate, one
// another keystore signed, a key that is not the certificate's, documents whose
// signature does not hold), or "" when it is sound.
std::string enclave_problem(const std::filesystem::path& dir, const std::string& name, std::time_t now);

// The participant QoS properties that make a participant enclave `name` of the
// keystore at `dir`: the three plugins by full path, and the enclave's files.
std::vector<std::pair<std::string, std::string>> participant_properties(const std::filesystem::path& dir,
                                                                        const std::string& name);

// The enclaves in the keystore at `dir` (names relative to DIR/enclaves), sorted.
std::vector<std::string> list_enclaves(const std::filesystem::path& dir);

}  // namespace exg::security
