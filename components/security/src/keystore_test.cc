#include "saviour/security/keystore.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace saviour::security {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("saviour_keystore_test_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    ASSERT_TRUE(CreateKeystore(dir_, {}).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  static void Write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::trunc) << text;
  }
  int64_t Now() const { return static_cast<int64_t>(std::time(nullptr)); }

  std::string dir_;
};

TEST_F(KeystoreTest, AnIssuedEnclaveChecksOutWithItsSubjectInItsPermissions) {
  ASSERT_TRUE(AddEnclave(dir_, "/robot1/navigation", {}).ok());
  const EnclaveFiles f = FilesOf(dir_, "/robot1/navigation");
  EXPECT_EQ(f.folder, dir_ + "/enclaves/robot1/navigation");
  const Status s = DiagnoseEnclave(dir_, "/robot1/navigation", Now());
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(CertificateSubject(f.certificate).value(), "CN=/robot1/navigation,O=Saviour");
  const std::string permissions = Read(f.folder + "/permissions.xml");
  EXPECT_THAT(permissions, HasSubstr("<subject_name>CN=/robot1/navigation,O=Saviour<"));
  EXPECT_THAT(permissions, HasSubstr("<topic>rt/robot1/cmd_vel</topic>"));
  // The signed document carries the same text, clear-signed (S/MIME multipart/signed).
  const std::string signed_permissions = Read(f.permissions);
  EXPECT_THAT(signed_permissions, HasSubstr("multipart/signed"));
  EXPECT_THAT(signed_permissions, HasSubstr("<topic>rt/robot1/cmd_vel</topic>"));
  EXPECT_EQ(fs::status(f.private_key).permissions() & fs::perms::others_read, fs::perms::none);
}

TEST_F(KeystoreTest, AnExistingKeystoreIsNeverOverwritten) {
  const Status s = CreateKeystore(dir_, {});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("already holds a keystore"));
}

TEST_F(KeystoreTest, AnEnclaveThePolicyDoesNotKnowIsNotIssued) {
  const Status s = AddEnclave(dir_, "/intruder", {});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("no rule for enclave '/intruder'"));
  EXPECT_FALSE(AddEnclave(dir_ + "/nowhere", "/sim", {}).ok());
}

TEST_F(KeystoreTest, AnExpiredCertificateIsNamedWithItsDate) {
  Validity expired;
  expired.not_before_s = Now() - 10 * 86400;
  expired.not_after_s = Now() - 86400;
  ASSERT_TRUE(AddEnclave(dir_, "/robot1/navigation", expired).ok());
  const Status s = DiagnoseEnclave(dir_, "/robot1/navigation", Now());
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("the certificate expired on"));
  Validity future;
  future.not_before_s = Now() + 86400;
  ASSERT_TRUE(AddEnclave(dir_, "/robot1/slam", future).ok());
  EXPECT_THAT(DiagnoseEnclave(dir_, "/robot1/slam", Now()).message(),
              HasSubstr("not valid before"));
}

TEST_F(KeystoreTest, TamperedPermissionsAndGovernanceFailTheirSignature) {
  ASSERT_TRUE(AddEnclave(dir_, "/observer", {}).ok());
  const EnclaveFiles f = FilesOf(dir_, "/observer");
  const std::string original = Read(f.permissions);
  std::string tampered = original;
  const size_t at = tampered.find("rt/*/pose");
  ASSERT_NE(at, std::string::npos);
  tampered.replace(at, 9, "rt/*/vict");  // same length: only the signature can tell
  Write(f.permissions, tampered);
  Status s = DiagnoseEnclave(dir_, "/observer", Now());
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("permissions"));
  EXPECT_THAT(s.message(), HasSubstr("signature does not verify"));
  Write(f.permissions, original);
  ASSERT_TRUE(DiagnoseEnclave(dir_, "/observer", Now()).ok());

  std::string governance = Read(f.governance);
  const size_t rtps = governance.find("<rtps_protection_kind>SIGN");
  ASSERT_NE(rtps, std::string::npos);
  governance.replace(rtps, 26, "<rtps_protection_kind>NONE");
  Write(f.governance, governance);
  s = DiagnoseEnclave(dir_, "/observer", Now());
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("governance"));
}

TEST_F(KeystoreTest, ACertificateFromAnotherKeystoreDoesNotVerify) {
  ASSERT_TRUE(AddEnclave(dir_, "/robot1/navigation", {}).ok());
  const std::string other = dir_ + "_other";
  fs::remove_all(other);
  ASSERT_TRUE(CreateKeystore(other, {}).ok());
  ASSERT_TRUE(AddEnclave(other, "/robot1/navigation", {}).ok());
  fs::copy_file(FilesOf(other, "/robot1/navigation").certificate,
                FilesOf(dir_, "/robot1/navigation").certificate,
                fs::copy_options::overwrite_existing);
  const Status s = DiagnoseEnclave(dir_, "/robot1/navigation", Now());
  fs::remove_all(other);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("does not verify against the identity CA"));
}

TEST_F(KeystoreTest, MissingFilesAreNamed) {
  EXPECT_THAT(DiagnoseEnclave(dir_, "/sim", Now()).message(), HasSubstr("does not exist"));
  ASSERT_TRUE(AddEnclave(dir_, "/sim", {}).ok());
  fs::remove(FilesOf(dir_, "/sim").private_key);
  EXPECT_THAT(DiagnoseEnclave(dir_, "/sim", Now()).message(), HasSubstr("key.pem is missing"));
}

}  // namespace
}  // namespace saviour::security
