// DDS Security (Fast DDS 2.9.1 builtin plugins: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC)
// from a security directory made by deploy/security/make_security.sh:
//
//   DIR/identity_ca.pem          identity CA certificate (authenticates participants)
//   DIR/permissions_ca.pem       permissions CA certificate (signs governance and permissions)
//   DIR/governance.p7s           governance document (S/MIME signed), the same on every host
//   DIR/<identity>/cert.pem      the component's certificate, signed by the identity CA
//   DIR/<identity>/key.pem       its private key
//   DIR/<identity>/permissions.p7s  its permissions (S/MIME signed by the permissions CA)
//
// Fast DDS refuses bad files without saying why, so every file is checked here first (with
// OpenSSL, like `openssl verify`, `openssl smime -verify` and `openssl x509 -checkend 0`) and a
// SecurityError names the file and what is wrong with it.
#pragma once

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <string>

#include "aftc/dds/participant.hpp"

namespace aftc::dds {

/// A security file is missing, unreadable, not signed by its CA, expired or inconsistent.
class SecurityError : public DdsError {
 public:
  using DdsError::DdsError;
};

struct SecurityFiles {
  std::string identity;  ///< the component whose identity is used (subdirectory name)
  std::string identity_ca, permissions_ca, governance, certificate, private_key, permissions;
};

/// The file names for `identity` in `dir` (absolute paths). Does not check anything.
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// Checks every file: readable; the certificate verifies against the identity CA and is within
/// its validity; the private key belongs to the certificate; governance and permissions verify
/// against the permissions CA (not tampered); the permissions' subject equals the certificate's
/// subject and its grant is valid now. Throws SecurityError naming the file and the problem.
/// Returns the certificate's subject (RFC 2253).
std::string validate_security_files(const SecurityFiles& files);

/// The participant properties that enable the builtin plugins with these files.
eprosima::fastrtps::rtps::PropertyPolicy security_properties(const SecurityFiles& files);

}  // namespace aftc::dds
