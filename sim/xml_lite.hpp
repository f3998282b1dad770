// XML for CCSDS navigation messages (the XML form of an OPM, CCSDS 502.0-B / 505.0-B), read
// with expat (Debian's libexpat1-dev) into a small tree: elements with attributes and
// character data (CDATA included), the predefined entities and character references
// decoded, comments and processing instructions skipped, the document taken as UTF-8.
// Refused: a DOCTYPE (so no DTD, no entity declaration, no external entity: nothing can
// expand into more text than the file holds), a document over kMaxXmlBytes, more than
// kMaxXmlElements elements, nesting deeper than kMaxXmlDepth, and everything expat finds
// not well-formed. No namespaces beyond keeping a prefix in the name.
// Every element keeps the line it starts on, for the caller's messages.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tiltops::sim {

inline constexpr std::size_t kMaxXmlBytes = 16u << 20;
inline constexpr std::size_t kMaxXmlElements = 10000;
inline constexpr int kMaxXmlDepth = 32;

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
// the root, an unknown entity, a DOCTYPE, one of the bounds above).
XmlElement ParseXml(std::string_view text, const std::string& source);

}  // namespace tiltops::sim
