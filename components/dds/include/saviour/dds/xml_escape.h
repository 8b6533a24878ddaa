// EscapeXml: text made safe for XML and HTML content and attribute values (&, <, >, ").
// Used where the project writes such documents itself: DDS Security permissions and the
// mission report's pages. Pure, header-only.
#ifndef SAVIOUR_DDS_XML_ESCAPE_H_
#define SAVIOUR_DDS_XML_ESCAPE_H_

#include <string>

namespace saviour::dds {

inline std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_XML_ESCAPE_H_
