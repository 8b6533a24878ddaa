// A DDS Security keystore in SROS2's layout: an identity CA and a permissions CA (EC P-256),
// the governance signed by the permissions CA, and one enclave per identity with its key, its
// certificate (signed by the identity CA) and its permissions (signed by the permissions CA).
//
//   DIR/policy.yaml                                the topic policy the keystore was made from
//   DIR/public/{identity,permissions}_ca.cert.pem  the CAs' certificates
//   DIR/private/{identity,permissions}_ca.key.pem  the CAs' keys (keep this folder safe)
//   DIR/enclaves/governance.{xml,p7s}
//   DIR/enclaves/<enclave>/  cert.pem key.pem permissions.{xml,p7s} governance.p7s
//                            identity_ca.cert.pem permissions_ca.cert.pem
//
// Uses OpenSSL; functions are thread-compatible (no shared state beyond the files).
#ifndef SAVIOUR_SECURITY_KEYSTORE_H_
#define SAVIOUR_SECURITY_KEYSTORE_H_

#include <cstdint>
#include <optional>
#include <string>

#include "saviour/dds/status.h"
#include "saviour/security/policy.h"

namespace saviour::security {

struct Validity {
  // Unix seconds; unset = from now (minus one hour of clock skew) for `days` days.
  std::optional<int64_t> not_before_s, not_after_s;
  int days = 3650;
};

struct KeystoreOptions {
  std::string policy_yaml;  // "" = the built-in policy
  std::string policy_origin = "built-in policy";
  Validity validity;  // of the CAs
};

// Creates the CAs, copies the policy in and signs the governance. Fails if DIR already holds
// a keystore (its CA key exists), so a keystore is never overwritten by accident.
Status CreateKeystore(const std::string& dir, const KeystoreOptions& options);

// True iff DIR holds a keystore made by CreateKeystore.
bool KeystoreExists(const std::string& dir);

// Issues enclave `name` (e.g. "/robot1/navigation"): key, certificate with subject
// "CN=<name>,O=Saviour", and permissions from the keystore's policy. Re-adding replaces it.
Status AddEnclave(const std::string& dir, const std::string& name, const Validity& validity);

// Paths of one enclave's files (they may not exist).
struct EnclaveFiles {
  std::string folder;
  std::string identity_ca, certificate, private_key;
  std::string permissions_ca, governance, permissions;
};
EnclaveFiles FilesOf(const std::string& dir, const std::string& name);

// Explains what is wrong with an enclave, as DDS Security would find it: a missing file, an
// expired or not-yet-valid certificate, a certificate the identity CA did not sign, a
// governance or permissions document whose signature does not verify (tampered), or no grant
// for the enclave's subject. OK when everything checks out. `now_s` is Unix seconds.
Status DiagnoseEnclave(const std::string& dir, const std::string& name, int64_t now_s);

// The certificate's subject as RFC 2253 text ("CN=/robot1/navigation,O=Saviour").
Result<std::string> CertificateSubject(const std::string& certificate_pem_path);

}  // namespace saviour::security

#endif  // SAVIOUR_SECURITY_KEYSTORE_H_
