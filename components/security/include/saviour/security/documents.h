// The DDS Security XML documents (OMG DDS Security 1.1, section 9.4): governance from the
// policy's protection settings, permissions from one enclave's grant. Pure text generation.
#ifndef SAVIOUR_SECURITY_DOCUMENTS_H_
#define SAVIOUR_SECURITY_DOCUMENTS_H_

#include <cstdint>
#include <string>

#include "saviour/security/policy.h"

namespace saviour::security {

std::string GovernanceXml(const GovernanceOptions& governance);

// `subject` is the certificate's RFC 2253 subject; validity in Unix seconds.
std::string PermissionsXml(const Grant& grant, const std::string& subject,
                           const GovernanceOptions& governance, int64_t not_before_s,
                           int64_t not_after_s);

// "2026-12-13T22:50:55Z"
std::string IsoTimeUtc(int64_t unix_s);

}  // namespace saviour::security

#endif  // SAVIOUR_SECURITY_DOCUMENTS_H_
