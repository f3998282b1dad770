// The small part of XML 1.0 that CCSDS navigation messages use (the XML form of an OPM,
// CCSDS 502.0-B / 505.0-B): elements with attributes and character data, comments,
// processing instructions and the XML declaration, CDATA sections, the five predefined
// entities and ASCII character references. No DTDs (a DOCTYPE is refused: nothing here
// expands entities), no namespaces beyond keeping a prefix in the name.
// Every element keeps the line it starts on, for the caller's messages.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tiltops::sim {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  // the character data directly inside, trimmed
  std::vector<XmlElement> children;
  int line = 0;
  const std::string* Attribute(std::string_view key) const;
};

// The document's root element. Throws std::invalid_argument "SOURCE:LINE: <element> what"
// for anything malformed (an unclosed or mismatched element, a bad attribute, text after
// the root, an unknown entity, nesting deeper than 32).
XmlElement ParseXml(std::string_view text, const std::string& source);

}  // namespace tiltops::sim
