#include "saviour/security/keystore.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "saviour/security/documents.h"

namespace saviour::security {
namespace {

namespace fs = std::filesystem;

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;

const char* const kOrganisation = "Saviour";

// The OpenSSL error queue as text (and cleared), for messages.
std::string OpenSslError() {
  std::string text;
  while (unsigned long e = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(e, buffer, sizeof(buffer));
    text += (text.empty() ? "" : "; ") + std::string(buffer);
  }
  return text.empty() ? "no OpenSSL detail" : text;
}

Result<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Status WriteFile(const std::string& path, const std::string& text, bool secret = false) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error("cannot write " + path);
    out << text;
    if (!out) return Status::Error("cannot write " + path);
  }
  if (secret) {
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace,
                    ec);
  }
  return Status();
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long length = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(length));
}

Key NewKey() { return Key(EVP_EC_gen("P-256")); }

std::string KeyPem(EVP_PKEY* key) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return BioText(bio.get());
}

std::string CertPem(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return BioText(bio.get());
}

Result<Key> LoadKey(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return Status::Error("cannot read key " + path);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) return Status::Error("cannot parse key " + path + ": " + OpenSslError());
  return key;
}

Result<Cert> LoadCert(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return Status::Error("cannot read certificate " + path);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return Status::Error("cannot parse certificate " + path + ": " + OpenSslError());
  return cert;
}

std::string Rfc2253(X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return BioText(bio.get());
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext != nullptr) {
    X509_add_ext(cert, ext, -1);
    X509_EXTENSION_free(ext);
  }
}

void ResolveValidity(const Validity& v, int64_t* not_before, int64_t* not_after) {
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  *not_before = v.not_before_s.value_or(now - 3600);
  *not_after = v.not_after_s.value_or(*not_before + static_cast<int64_t>(v.days) * 86400);
}

// A certificate for `subject_cn` with `key`, signed by `issuer_key` (self-signed when
// `issuer` is null). Subject "CN=<cn>,O=Saviour" in RFC 2253 order: O is added first because
// RFC 2253 prints the most specific element (the last in the certificate) first.
Result<Cert> MakeCertificate(const std::string& subject_cn, EVP_PKEY* key, X509* issuer,
                             EVP_PKEY* issuer_key, bool is_ca, int64_t not_before,
                             int64_t not_after) {
  Cert cert(X509_new());
  X509_set_version(cert.get(), 2);
  unsigned char serial[16];
  RAND_bytes(serial, sizeof(serial));
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial, sizeof(serial), nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  ASN1_TIME_set(X509_getm_notBefore(cert.get()), static_cast<time_t>(not_before));
  ASN1_TIME_set(X509_getm_notAfter(cert.get()), static_cast<time_t>(not_after));
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(kOrganisation), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(subject_cn.c_str()), -1, -1, 0);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  AddExtension(cert.get(), signer, NID_basic_constraints,
               is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  AddExtension(cert.get(), signer, NID_key_usage,
               is_ca ? "critical,keyCertSign,cRLSign,digitalSignature"
                     : "critical,digitalSignature,keyAgreement");
  AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (issuer != nullptr) AddExtension(cert.get(), signer, NID_authority_key_identifier, "keyid");
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) {
    return Status::Error("cannot sign the certificate for " + subject_cn + ": " + OpenSslError());
  }
  return cert;
}

// S/MIME, clear-signed (multipart/signed, text), as SROS2 writes governance and permissions.
Result<std::string> SignSmime(const std::string& document, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  Pkcs7 p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) return Status::Error("cannot sign: " + OpenSslError());
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) {
    return Status::Error("cannot write S/MIME: " + OpenSslError());
  }
  return BioText(out.get());
}

// Verifies an S/MIME document against `ca`; returns the signed content.
Result<std::string> VerifySmime(const std::string& path, X509* ca) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) return Status::Error("cannot read " + path);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) return Status::Error(path + " is not an S/MIME signed document: " + OpenSslError());
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    return Status::Error(path +
                         ": the signature does not verify against the permissions CA "
                         "(the document was changed after signing, or another CA signed it): " +
                         OpenSslError());
  }
  return BioText(out.get());
}

std::string Paths(const std::string& dir, const char* relative) {
  return (fs::path(dir) / relative).string();
}

std::string EnclaveFolder(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / "enclaves" / name.substr(name.empty() ? 0 : 1)).string();
}

Status CopyFile(const std::string& from, const std::string& to) {
  auto text = ReadFile(from);
  if (!text.ok()) return text.status();
  return WriteFile(to, text.value());
}

std::string TimeText(const ASN1_TIME* time) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  return BioText(bio.get());
}

}  // namespace

bool KeystoreExists(const std::string& dir) {
  return fs::exists(Paths(dir, "private/identity_ca.key.pem")) &&
         fs::exists(Paths(dir, "private/permissions_ca.key.pem")) &&
         fs::exists(Paths(dir, "policy.yaml"));
}

Status CreateKeystore(const std::string& dir, const KeystoreOptions& options) {
  if (KeystoreExists(dir)) {
    return Status::Error(dir +
                         " already holds a keystore (private/identity_ca.key.pem); "
                         "remove it first to start over");
  }
  const std::string yaml =
      options.policy_yaml.empty() ? SecurityPolicy::BuiltInYaml() : options.policy_yaml;
  auto policy = SecurityPolicy::Parse(yaml, options.policy_origin);
  if (!policy.ok()) return policy.status();
  int64_t not_before = 0, not_after = 0;
  ResolveValidity(options.validity, &not_before, &not_after);

  struct Ca {
    const char* cn;
    const char* cert_path;
    const char* key_path;
  };
  for (const Ca& ca :
       {Ca{"Saviour Identity CA", "public/identity_ca.cert.pem", "private/identity_ca.key.pem"},
        Ca{"Saviour Permissions CA", "public/permissions_ca.cert.pem",
           "private/permissions_ca.key.pem"}}) {
    Key key = NewKey();
    if (!key) return Status::Error("cannot make an EC P-256 key: " + OpenSslError());
    auto cert = MakeCertificate(ca.cn, key.get(), nullptr, key.get(), true, not_before, not_after);
    if (!cert.ok()) return cert.status();
    if (Status s = WriteFile(Paths(dir, ca.key_path), KeyPem(key.get()), true); !s.ok()) return s;
    if (Status s = WriteFile(Paths(dir, ca.cert_path), CertPem(cert.value().get())); !s.ok()) {
      return s;
    }
  }
  if (Status s = WriteFile(Paths(dir, "policy.yaml"), yaml); !s.ok()) return s;

  auto ca_key = LoadKey(Paths(dir, "private/permissions_ca.key.pem"));
  if (!ca_key.ok()) return ca_key.status();
  auto ca_cert = LoadCert(Paths(dir, "public/permissions_ca.cert.pem"));
  if (!ca_cert.ok()) return ca_cert.status();
  const std::string governance = GovernanceXml(policy.value().governance());
  auto signed_governance = SignSmime(governance, ca_cert.value().get(), ca_key.value().get());
  if (!signed_governance.ok()) return signed_governance.status();
  if (Status s = WriteFile(Paths(dir, "enclaves/governance.xml"), governance); !s.ok()) return s;
  return WriteFile(Paths(dir, "enclaves/governance.p7s"), signed_governance.value());
}

EnclaveFiles FilesOf(const std::string& dir, const std::string& name) {
  EnclaveFiles f;
  f.folder = EnclaveFolder(dir, name);
  f.identity_ca = f.folder + "/identity_ca.cert.pem";
  f.certificate = f.folder + "/cert.pem";
  f.private_key = f.folder + "/key.pem";
  f.permissions_ca = f.folder + "/permissions_ca.cert.pem";
  f.governance = f.folder + "/governance.p7s";
  f.permissions = f.folder + "/permissions.p7s";
  return f;
}

Status AddEnclave(const std::string& dir, const std::string& name, const Validity& validity) {
  if (!KeystoreExists(dir)) {
    return Status::Error(dir + " is not a keystore (run `saviour keystore create " + dir +
                         "` first)");
  }
  auto policy = SecurityPolicy::LoadFile(Paths(dir, "policy.yaml"));
  if (!policy.ok()) return policy.status();
  auto grant = policy.value().GrantFor(name);
  if (!grant.ok()) return grant.status();

  auto id_key = LoadKey(Paths(dir, "private/identity_ca.key.pem"));
  auto id_cert = LoadCert(Paths(dir, "public/identity_ca.cert.pem"));
  auto perm_key = LoadKey(Paths(dir, "private/permissions_ca.key.pem"));
  auto perm_cert = LoadCert(Paths(dir, "public/permissions_ca.cert.pem"));
  for (const Status* s :
       {&id_key.status(), &id_cert.status(), &perm_key.status(), &perm_cert.status()}) {
    if (!s->ok()) return *s;
  }
  int64_t not_before = 0, not_after = 0;
  ResolveValidity(validity, &not_before, &not_after);
  Key key = NewKey();
  if (!key) return Status::Error("cannot make an EC P-256 key: " + OpenSslError());
  auto cert = MakeCertificate(name, key.get(), id_cert.value().get(), id_key.value().get(), false,
                              not_before, not_after);
  if (!cert.ok()) return cert.status();
  const std::string subject = Rfc2253(X509_get_subject_name(cert.value().get()));
  const std::string permissions =
      PermissionsXml(grant.value(), subject, policy.value().governance(), not_before, not_after);
  auto signed_permissions = SignSmime(permissions, perm_cert.value().get(), perm_key.value().get());
  if (!signed_permissions.ok()) return signed_permissions.status();

  const EnclaveFiles f = FilesOf(dir, name);
  for (Status s : {WriteFile(f.private_key, KeyPem(key.get()), true),
                   WriteFile(f.certificate, CertPem(cert.value().get())),
                   WriteFile(f.folder + "/permissions.xml", permissions),
                   WriteFile(f.permissions, signed_permissions.value()),
                   CopyFile(Paths(dir, "enclaves/governance.p7s"), f.governance),
                   CopyFile(Paths(dir, "public/identity_ca.cert.pem"), f.identity_ca),
                   CopyFile(Paths(dir, "public/permissions_ca.cert.pem"), f.permissions_ca)}) {
    if (!s.ok()) return s;
  }
  return Status();
}

Result<std::string> CertificateSubject(const std::string& certificate_pem_path) {
  auto cert = LoadCert(certificate_pem_path);
  if (!cert.ok()) return cert.status();
  return Rfc2253(X509_get_subject_name(cert.value().get()));
}

Status DiagnoseEnclave(const std::string& dir, const std::string& name, int64_t now_s) {
  const EnclaveFiles f = FilesOf(dir, name);
  const std::string who = "enclave " + name + " (" + f.folder + ")";
  if (!fs::is_directory(f.folder)) {
    return Status::Error(who + " does not exist: run `saviour keystore add " + dir + " " + name +
                         "`");
  }
  for (const std::string* path : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca,
                                  &f.governance, &f.permissions}) {
    if (!fs::exists(*path)) return Status::Error(who + ": " + *path + " is missing");
  }
  auto cert = LoadCert(f.certificate);
  if (!cert.ok()) return Status::Error(who + ": " + cert.status().message());
  auto ca = LoadCert(f.identity_ca);
  if (!ca.ok()) return Status::Error(who + ": " + ca.status().message());
  if (!LoadKey(f.private_key).ok()) return Status::Error(who + ": cannot parse key.pem");
  const time_t now = static_cast<time_t>(now_s);
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.value().get());
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.value().get());
  if (X509_cmp_time(not_after, const_cast<time_t*>(&now)) < 0) {
    return Status::Error(who + ": the certificate expired on " + TimeText(not_after) +
                         "; issue a new one with `saviour keystore add " + dir + " " + name + "`");
  }
  if (X509_cmp_time(not_before, const_cast<time_t*>(&now)) > 0) {
    return Status::Error(who + ": the certificate is not valid before " + TimeText(not_before) +
                         " (is this machine's clock right?)");
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.value().get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.value().get(), nullptr);
  X509_STORE_CTX_set_time(ctx.get(), 0, now);
  if (X509_verify_cert(ctx.get()) != 1) {
    return Status::Error(who + ": the certificate does not verify against the identity CA: " +
                         X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) +
                         " (it was changed, or issued by another keystore)");
  }
  auto perm_ca = LoadCert(f.permissions_ca);
  if (!perm_ca.ok()) return Status::Error(who + ": " + perm_ca.status().message());
  auto governance = VerifySmime(f.governance, perm_ca.value().get());
  if (!governance.ok()) return Status::Error(who + ": governance " + governance.status().message());
  auto permissions = VerifySmime(f.permissions, perm_ca.value().get());
  if (!permissions.ok()) {
    return Status::Error(who + ": permissions " + permissions.status().message());
  }
  const std::string subject = Rfc2253(X509_get_subject_name(cert.value().get()));
  if (permissions.value().find("<subject_name>" + subject + "</subject_name>") ==
      std::string::npos) {
    return Status::Error(who + ": the permissions grant no subject '" + subject +
                         "' (cert.pem and permissions.p7s come from different enclaves)");
  }
  return Status();
}

}  // namespace saviour::security
