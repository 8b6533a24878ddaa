// saviour-keystore (run as `saviour keystore ...`): DDS Security keystores (docs/SECURITY.md).
//
//   saviour keystore create DIR [--policy FILE] [--days N]
//   saviour keystore add DIR NAME... [--days N] [--not-before T --not-after T]
//   saviour keystore check DIR NAME...
//
// T is UTC, "2026-12-13T22:00:00Z". Exit code 1 on failure, 2 on bad arguments.

#include <CLI/CLI.hpp>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "saviour/security/keystore.h"

namespace {

using saviour::Status;

bool ParseUtc(const std::string& text, int64_t* out) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  if (end == nullptr || *end != '\0') return false;
  *out = static_cast<int64_t>(timegm(&tm));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS Security keystores: CAs, governance, one identity per enclave"};
  app.require_subcommand(1);

  std::string dir, policy_file, not_before, not_after;
  std::vector<std::string> names;
  int days = 3650;

  CLI::App* create = app.add_subcommand("create", "Create the CAs and the signed governance");
  create->add_option("dir", dir, "Keystore folder")->required();
  create->add_option("--policy", policy_file,
                     "Topic policy YAML (default: launch_configs/security_policy.yaml, built in)");
  create->add_option("--days", days, "Validity of the CAs in days")->check(CLI::PositiveNumber);

  CLI::App* add = app.add_subcommand("add", "Issue enclaves: key, certificate, permissions");
  add->add_option("dir", dir, "Keystore folder")->required();
  add->add_option("names", names, "Enclave names, e.g. /robot1/navigation")->required();
  add->add_option("--days", days, "Validity in days")->check(CLI::PositiveNumber);
  add->add_option("--not-before", not_before, "Start of validity, UTC (YYYY-MM-DDTHH:MM:SSZ)");
  add->add_option("--not-after", not_after, "End of validity, UTC (YYYY-MM-DDTHH:MM:SSZ)");

  CLI::App* check = app.add_subcommand("check", "Explain what DDS Security would refuse");
  check->add_option("dir", dir, "Keystore folder")->required();
  check->add_option("names", names, "Enclave names")->required();

  CLI11_PARSE(app, argc, argv);

  saviour::security::Validity validity;
  validity.days = days;
  for (auto [text, out] : {std::pair{&not_before, &validity.not_before_s},
                           std::pair{&not_after, &validity.not_after_s}}) {
    if (text->empty()) continue;
    int64_t value = 0;
    if (!ParseUtc(*text, &value)) {
      std::cerr << "error: '" << *text << "' is not a UTC time like 2026-12-13T22:00:00Z\n";
      return 2;
    }
    *out = value;
  }
  if (validity.not_before_s && validity.not_after_s &&
      *validity.not_after_s <= *validity.not_before_s) {
    std::cerr << "error: --not-after must be later than --not-before\n";
    return 2;
  }

  if (create->parsed()) {
    saviour::security::KeystoreOptions options;
    options.validity = validity;
    if (!policy_file.empty()) {
      std::ifstream in(policy_file);
      if (!in) {
        std::cerr << "error: cannot read policy " << policy_file << "\n";
        return 1;
      }
      std::stringstream text;
      text << in.rdbuf();
      options.policy_yaml = text.str();
      options.policy_origin = policy_file;
    }
    if (Status s = saviour::security::CreateKeystore(dir, options); !s.ok()) {
      std::cerr << "error: " << s.message() << "\n";
      return 1;
    }
    std::cout << "keystore " << dir << ": identity CA, permissions CA, governance signed\n";
    return 0;
  }
  if (add->parsed()) {
    for (const auto& name : names) {
      if (Status s = saviour::security::AddEnclave(dir, name, validity); !s.ok()) {
        std::cerr << "error: " << s.message() << "\n";
        return 1;
      }
      std::cout << "enclave " << name << ": " << saviour::security::FilesOf(dir, name).folder
                << "\n";
    }
    return 0;
  }
  int failures = 0;
  for (const auto& name : names) {
    const Status s = saviour::security::DiagnoseEnclave(dir, name, std::time(nullptr));
    if (s.ok()) {
      std::cout << "enclave " << name << ": ok\n";
    } else {
      std::cout << s.message() << "\n";
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
