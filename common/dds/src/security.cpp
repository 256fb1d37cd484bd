#include "aftc/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

namespace aftc::dds {

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail from OpenSSL";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw SecurityError("security file " + file + ": " + what);
}

BioPtr open_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "missing (see deploy/security/README.md for the layout)");
  BioPtr bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) fail(path, "cannot be read (permissions?)");
  return bio;
}

X509Ptr read_certificate(const std::string& path) {
  BioPtr bio = open_file(path);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(path, "not a PEM certificate (" + openssl_reason() + ")");
  return cert;
}

std::string subject_rfc2253(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

StorePtr store_of(X509* ca) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// `openssl verify -CAfile ca cert` (includes the validity period of both).
void verify_certificate(X509* cert, X509* ca, const std::string& cert_path, const std::string& ca_path) {
  StorePtr store = store_of(ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    fail(cert_path, std::string("does not verify against the identity CA ") + ca_path + ": " +
                        X509_verify_cert_error_string(err));
  }
}

// `openssl smime -verify -text -CAfile ca -in file`: returns the signed content (the XML).
std::string verify_signed_document(const std::string& path, X509* ca, const std::string& ca_path) {
  BioPtr in = open_file(path);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) fail(path, "not an S/MIME signed document (" + openssl_reason() + ")");
  StorePtr store = store_of(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "signature does not verify against the permissions CA " + ca_path +
                   " (tampered, or signed by another CA): " + openssl_reason());
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string xml_text(const std::string& xml, const std::string& tag) {
  const std::regex re("<" + tag + ">\\s*([^<]*?)\\s*</" + tag + ">");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string();
}

// "YYYY-MM-DDTHH:MM:SS" (UTC, as in DDS Security permissions) -> seconds since the epoch.
bool parse_utc(const std::string& text, std::time_t& out) {
  std::tm tm{};
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  out = timegm(&tm);
  return true;
}

void check_grant(const std::string& xml, const std::string& path, const std::string& subject) {
  const std::string granted = xml_text(xml, "subject_name");
  if (granted.empty()) fail(path, "no <subject_name> in the grant");
  if (granted != subject) {
    fail(path, "the grant is for subject '" + granted + "' but the certificate's subject is '" + subject + "'");
  }
  const std::time_t now = std::time(nullptr);
  std::time_t from = 0, until = 0;
  const std::string nb = xml_text(xml, "not_before"), na = xml_text(xml, "not_after");
  if (!parse_utc(nb, from)) fail(path, "<not_before> '" + nb + "' is not YYYY-MM-DDTHH:MM:SS");
  if (!parse_utc(na, until)) fail(path, "<not_after> '" + na + "' is not YYYY-MM-DDTHH:MM:SS");
  if (now > until) fail(path, "the permissions grant expired at " + na + " UTC (<not_after>)");
  if (now < from) fail(path, "the permissions grant is not valid before " + nb + " UTC (<not_before>)");
}

}  // namespace

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  const fs::path d = fs::absolute(dir);
  SecurityFiles f;
  f.identity = identity;
  f.identity_ca = (d / "identity_ca.pem").string();
  f.permissions_ca = (d / "permissions_ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.certificate = (d / identity / "cert.pem").string();
  f.private_key = (d / identity / "key.pem").string();
  f.permissions = (d / identity / "permissions.p7s").string();
  return f;
}

std::string validate_security_files(const SecurityFiles& f) {
  X509Ptr identity_ca = read_certificate(f.identity_ca);
  X509Ptr permissions_ca = read_certificate(f.permissions_ca);
  X509Ptr cert = read_certificate(f.certificate);
  verify_certificate(cert.get(), identity_ca.get(), f.certificate, f.identity_ca);
  {
    BioPtr bio = open_file(f.private_key);
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) fail(f.private_key, "not an unencrypted PEM private key (" + openssl_reason() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      fail(f.private_key, "does not belong to the certificate " + f.certificate);
    }
  }
  const std::string governance = verify_signed_document(f.governance, permissions_ca.get(), f.permissions_ca);
  if (governance.find("<domain_access_rules>") == std::string::npos) fail(f.governance, "no <domain_access_rules>");
  const std::string permissions = verify_signed_document(f.permissions, permissions_ca.get(), f.permissions_ca);
  const std::string subject = subject_rfc2253(cert.get());
  check_grant(permissions, f.permissions, subject);
  return subject;
}

eprosima::fastrtps::rtps::PropertyPolicy security_properties(const SecurityFiles& f) {
  eprosima::fastrtps::rtps::PropertyPolicy policy;
  auto& p = policy.properties();
  const auto add = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  // Without the crypto plugin, ENCRYPT rules fail silently (never match; NOTES.md).
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return policy;
}

}  // namespace aftc::dds
