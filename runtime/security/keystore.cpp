#include "runtime/security/keystore.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <memory>
#include <stdexcept>

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace fs = std::filesystem;

namespace exg::security {

namespace {

template <class T, void (*Free)(T*)>
struct Freer {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Freer<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Freer<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Freer<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Freer<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX, X509_STORE_CTX_free>>;

// libcrypto's own reason for the last failure, with what was being done.
[[noreturn]] void fail(const std::string& what) {
  char buf[256] = "no reason given";
  if (const unsigned long e = ERR_get_error()) ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  throw std::runtime_error(what + ": " + buf);
}

struct Paths {
  fs::path dir;
  fs::path identity_ca_cert() const { return dir / "public/identity_ca.cert.pem"; }
  fs::path permissions_ca_cert() const { return dir / "public/permissions_ca.cert.pem"; }
  fs::path identity_ca_key() const { return dir / "private/identity_ca.key.pem"; }
  fs::path permissions_ca_key() const { return dir / "private/permissions_ca.key.pem"; }
  fs::path governance_xml() const { return dir / "enclaves/governance.xml"; }
  fs::path governance() const { return dir / "enclaves/governance.p7s"; }
  fs::path enclave(const std::string& name) const { return dir / "enclaves" / name; }
};

// A secret (a private key) is created 0600 in a 0700 directory: never readable by
// others, not even for a moment.
void write_file(const fs::path& path, const std::string& text, bool secret = false) {
  const fs::path dir = path.parent_path();
  if (!fs::exists(dir)) {
    fs::create_directories(dir);
    if (secret) fs::permissions(dir, fs::perms::owner_all);
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, secret ? 0600 : 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  if (secret) ::fchmod(fd, 0600);  // a file that was there keeps its mode otherwise
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Key make_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) fail("making an EC P-256 key");
  return k;
}

std::string pem(const Key& k) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_PrivateKey(b.get(), k.get(), nullptr, nullptr, 0, nullptr, nullptr)) fail("writing a key");
  return bio_text(b.get());
}

std::string pem(const Cert& c) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_X509(b.get(), c.get())) fail("writing a certificate");
  return bio_text(b.get());
}

Cert load_cert(const fs::path& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) fail("opening " + path.string());
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(path.string() + " holds no PEM certificate");
  return c;
}

Key load_key(const fs::path& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) fail("opening " + path.string());
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) fail(path.string() + " holds no PEM private key");
  return k;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  const bool added = ext && X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (!added) fail(std::string("adding extension ") + value);
}

// A certificate for CN=`common_name` and `key`, signed by `issuer` with `issuer_key`
// (itself when issuer is null: a CA's own).
Cert make_cert(const std::string& common_name, const Key& key, X509* issuer, const Key& issuer_key,
               const Validity& v, bool ca) {
  Cert c(X509_new());
  std::unique_ptr<BIGNUM, Freer<BIGNUM, BN_free>> serial(BN_new());
  X509_NAME* name = X509_get_subject_name(c.get());
  if (!X509_set_version(c.get(), 2) || !BN_rand(serial.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) ||
      !BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(c.get())) ||
      !ASN1_TIME_set(X509_getm_notBefore(c.get()), v.not_before) ||
      !ASN1_TIME_set(X509_getm_notAfter(c.get()), v.not_after) || !X509_set_pubkey(c.get(), key.get()) ||
      !X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                                  reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1, 0))
    fail("making the certificate of " + common_name);
  X509* signer = issuer ? issuer : c.get();
  if (!X509_set_issuer_name(c.get(), X509_get_subject_name(signer))) fail("naming the issuer of " + common_name);
  add_extension(c.get(), signer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(c.get(), signer, NID_key_usage,
                ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement");
  add_extension(c.get(), signer, NID_subject_key_identifier, "hash");
  // Which CA signed it, by key: a certificate of another keystore's CA (of the same
  // name) is told apart before its signature is even checked.
  add_extension(c.get(), signer, NID_authority_key_identifier, "keyid:always");
  if (!X509_sign(c.get(), issuer_key.get(), EVP_sha256())) fail("signing the certificate of " + common_name);
  return c;
}

// `text` signed S/MIME by `cert`: a multipart message holding the text and a
// detached PKCS#7 signature.
std::string smime_sign(const std::string& text, const Cert& cert, const Key& key) {
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Pkcs7 p7(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) fail("signing a document");
  Bio out(BIO_new(BIO_s_mem()));
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags)) fail("writing a signed document");
  return bio_text(out.get());
}

// "" when `ca` signed the S/MIME document at `path`; else why not.
std::string smime_problem(const fs::path& path, const Cert& ca) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) return "cannot read " + path.string();
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    ERR_clear_error();
    return path.string() + " is not an S/MIME signed document";
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    char buf[256];
    ERR_error_string_n(ERR_get_error(), buf, sizeof buf);
    ERR_clear_error();
    return path.string() + " is not signed by the keystore's permissions CA (" + buf + ")";
  }
  return "";
}

std::string utc(const ASN1_TIME* t) {
  std::tm tm{};
  if (!ASN1_TIME_to_tm(t, &tm)) return "(an unreadable time)";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// Why `cert` (at `path`) does not hold as issued by `ca` at `now`, or "".
std::string cert_problem(const Cert& cert, const fs::path& path, const Cert& ca, const fs::path& ca_path,
                         std::time_t now) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  X509_STORE_CTX_set_time(ctx.get(), 0, now);
  if (X509_verify_cert(ctx.get()) == 1) return "";
  const int err = X509_STORE_CTX_get_error(ctx.get());
  // The chain is the enclave's certificate (depth 0) and the CA (1): say which failed.
  const X509* failed = X509_STORE_CTX_get_current_cert(ctx.get());
  if (!failed) failed = cert.get();
  ERR_clear_error();
  const std::string what = X509_STORE_CTX_get_error_depth(ctx.get()) > 0
                               ? "the keystore's identity CA (" + ca_path.string() + ")"
                               : "its identity certificate (" + path.string() + ")";
  switch (err) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      return what + " expired on " + utc(X509_get0_notAfter(failed));
    case X509_V_ERR_CERT_NOT_YET_VALID:
      return what + " is not valid before " + utc(X509_get0_notBefore(failed));
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      return what + " is not signed by the keystore's identity CA (" + ca_path.string() + ")";
    default:
      return what + " does not verify against " + ca_path.string() + ": " + X509_verify_cert_error_string(err);
  }
}

void check_enclave_name(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.back() == '/' || name.find("//") != std::string::npos ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-/") !=
          std::string::npos ||
      name == "governance.xml" || name == "governance.p7s")
    throw std::runtime_error("'" + name + "' cannot be an enclave name: letters, digits, '_', '-' and '/' between parts");
  for (std::size_t b = 0; b <= name.size();) {  // no "." or ".." parts
    const std::size_t e = std::min(name.find('/', b), name.size());
    if (name.substr(b, e - b) == "." || name.substr(b, e - b) == "..") throw std::runtime_error("bad enclave " + name);
    b = e + 1;
  }
}

}  // namespace

Validity validity_for(int days, std::time_t from) {
  if (days <= 0) throw std::runtime_error("a validity of " + std::to_string(days) + " days");
  // From an hour ago by default: a peer whose clock is a little behind still takes it.
  const std::time_t start = from ? from : std::time(nullptr) - 3600;
  return {start, start + static_cast<std::time_t>(days) * 86400};
}

void create_keystore(const fs::path& dir, const Validity& validity) {
  const Paths p{dir};
  if (fs::exists(p.identity_ca_cert()) || fs::exists(p.permissions_ca_cert()))
    throw std::runtime_error(dir.string() + " holds a keystore already (public/*_ca.cert.pem); "
                             "remove it or choose another directory");
  const Key identity_key = make_key(), permissions_key = make_key();
  const Cert identity_ca =
      make_cert("exgrasp identity CA", identity_key, nullptr, identity_key, validity, /*ca=*/true);
  const Cert permissions_ca =
      make_cert("exgrasp permissions CA", permissions_key, nullptr, permissions_key, validity, /*ca=*/true);
  write_file(p.identity_ca_key(), pem(identity_key), /*secret=*/true);
  write_file(p.permissions_ca_key(), pem(permissions_key), /*secret=*/true);
  write_file(p.identity_ca_cert(), pem(identity_ca));
  write_file(p.permissions_ca_cert(), pem(permissions_ca));
  const std::string governance = governance_xml();
  write_file(p.governance_xml(), governance);
  write_file(p.governance(), smime_sign(governance, permissions_ca, permissions_key));
}

void create_enclave(const fs::path& dir, const std::string& name, const Grants& grants, const Validity& validity) {
  check_enclave_name(name);
  const Paths p{dir};
  if (!fs::exists(p.identity_ca_key()) || !fs::exists(p.permissions_ca_key()))
    throw std::runtime_error(dir.string() + " is not a keystore (no private/*_ca.key.pem): make one with "
                             "`exg security create-keystore " + dir.string() + "`");
  const Cert identity_ca = load_cert(p.identity_ca_cert()), permissions_ca = load_cert(p.permissions_ca_cert());
  const Key identity_ca_key = load_key(p.identity_ca_key()), permissions_ca_key = load_key(p.permissions_ca_key());
  // Not past either CA: a certificate would be refused once its CA is gone anyway.
  Validity v = validity;
  for (const Cert* ca : {&identity_ca, &permissions_ca}) {
    std::tm tm{};
    if (ASN1_TIME_to_tm(X509_get0_notAfter(ca->get()), &tm)) v.not_after = std::min(v.not_after, timegm(&tm));
  }
  if (v.not_after <= v.not_before)
    throw std::runtime_error("the keystore's CAs are not valid after " + utc(X509_get0_notAfter(identity_ca.get())) +
                             ": make a new keystore");
  const Key key = make_key();
  const Cert cert = make_cert(name, key, identity_ca.get(), identity_ca_key, v, /*ca=*/false);
  const fs::path e = p.enclave(name);
  write_file(e / "key.pem", pem(key), /*secret=*/true);
  write_file(e / "cert.pem", pem(cert));
  const std::string permissions = permissions_xml(name, "CN=" + name, grants, v.not_before, v.not_after);
  write_file(e / "permissions.xml", permissions);
  write_file(e / "permissions.p7s", smime_sign(permissions, permissions_ca, permissions_ca_key));
}

std::string enclave_problem(const fs::path& dir, const std::string& name, std::time_t now) {
  const Paths p{dir};
  const std::string prefix = "enclave '" + name + "' of keystore " + dir.string() + ": ";
  try {
    check_enclave_name(name);
  } catch (const std::exception& e) {
    return prefix + e.what();
  }
  for (const fs::path& f : {p.identity_ca_cert(), p.permissions_ca_cert(), p.governance()})
    if (!fs::exists(f)) return prefix + "no " + f.string() + " (is it a keystore? `exg security create-keystore`)";
  const fs::path e = p.enclave(name);
  if (!fs::is_directory(e))
    return prefix + "no such enclave (" + e.string() + "): make it with `exg security create-enclave " + dir.string() +
           " " + name + " ...`";
  for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"})
    if (!fs::exists(e / f)) return prefix + "no " + (e / f).string();
  try {
    const Cert identity_ca = load_cert(p.identity_ca_cert()), permissions_ca = load_cert(p.permissions_ca_cert());
    const Cert cert = load_cert(e / "cert.pem");
    if (std::string why = cert_problem(cert, e / "cert.pem", identity_ca, p.identity_ca_cert(), now); !why.empty())
      return prefix + why;
    const Key key = load_key(e / "key.pem");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return prefix + (e / "key.pem").string() + " is not the key of " + (e / "cert.pem").string();
    }
    for (const fs::path& doc : {p.governance(), e / "permissions.p7s"})
      if (std::string why = smime_problem(doc, permissions_ca); !why.empty()) return prefix + why;
  } catch (const std::exception& ex) {
    return prefix + ex.what();
  }
  return "";
}

std::vector<std::pair<std::string, std::string>> participant_properties(const fs::path& dir,
                                                                        const std::string& name) {
  const Paths p{fs::absolute(dir)};
  const fs::path e = p.enclave(name);
  const std::string plugins = EXG_DDS_SECURITY_PLUGIN_DIR;
  const auto file = [](const fs::path& f) { return "file:" + f.string(); };
  return {
      {"dds.sec.auth.library.path", plugins + "/libdds_security_auth.so"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", plugins + "/libdds_security_crypto.so"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", plugins + "/libdds_security_ac.so"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", file(p.identity_ca_cert())},
      {"dds.sec.auth.identity_certificate", file(e / "cert.pem")},
      {"dds.sec.auth.private_key", file(e / "key.pem")},
      {"dds.sec.access.permissions_ca", file(p.permissions_ca_cert())},
      {"dds.sec.access.governance", file(p.governance())},
      {"dds.sec.access.permissions", file(e / "permissions.p7s")},
  };
}

std::vector<std::string> list_enclaves(const fs::path& dir) {
  std::vector<std::string> names;
  const fs::path root = Paths{dir}.enclave("");
  if (!fs::is_directory(root)) return names;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file() && entry.path().filename() == "cert.pem")
      names.push_back(fs::relative(entry.path().parent_path(), root).string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace exg::security
