#include "saviour/security/documents.h"

#include <ctime>
#include <sstream>

#include "saviour/dds/xml_escape.h"

namespace saviour::security {
namespace {

const char* Bool(bool value) { return value ? "true" : "false"; }

void Domains(std::ostringstream& out, const GovernanceOptions& g, const char* indent) {
  out << indent << "<domains>\n"
      << indent << "  <id_range><min>" << g.domain_min << "</min><max>" << g.domain_max
      << "</max></id_range>\n"
      << indent << "</domains>\n";
}

void Topics(std::ostringstream& out, const char* element, const std::vector<std::string>& topics) {
  if (topics.empty()) return;
  out << "        <" << element << ">\n          <topics>\n";
  for (const auto& topic : topics)
    out << "            <topic>" << dds::EscapeXml(topic) << "</topic>\n";
  out << "          </topics>\n        </" << element << ">\n";
}

}  // namespace

std::string IsoTimeUtc(int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string GovernanceXml(const GovernanceOptions& g) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n    <domain_rule>\n";
  Domains(out, g, "      ");
  out << "      <allow_unauthenticated_participants>" << Bool(g.allow_unauthenticated_participants)
      << "</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>" << Bool(g.enable_join_access_control)
      << "</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << ProtectionName(g.discovery)
      << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>" << ProtectionName(g.liveliness)
      << "</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>" << ProtectionName(g.rtps) << "</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n        <topic_rule>\n"
      << "          <topic_expression>*</topic_expression>\n"
      << "          <enable_discovery_protection>" << Bool(g.discovery != Protection::kNone)
      << "</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>" << Bool(g.liveliness != Protection::kNone)
      << "</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << ProtectionName(g.metadata)
      << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << ProtectionName(g.data) << "</data_protection_kind>\n"
      << "        </topic_rule>\n      </topic_access_rules>\n"
      << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return out.str();
}

std::string PermissionsXml(const Grant& grant, const std::string& subject,
                           const GovernanceOptions& g, int64_t not_before_s, int64_t not_after_s) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
         "omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n    <grant name=\"" << dds::EscapeXml(grant.enclave) << "\">\n"
      << "      <subject_name>" << dds::EscapeXml(subject) << "</subject_name>\n"
      << "      <validity>\n        <not_before>" << IsoTimeUtc(not_before_s)
      << "</not_before>\n        <not_after>" << IsoTimeUtc(not_after_s)
      << "</not_after>\n      </validity>\n";
  if (!grant.publish.empty() || !grant.subscribe.empty()) {
    out << "      <allow_rule>\n";
    Domains(out, g, "        ");
    Topics(out, "publish", grant.publish);
    Topics(out, "subscribe", grant.subscribe);
    out << "      </allow_rule>\n";
  }
  out << "      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return out.str();
}

}  // namespace saviour::security
