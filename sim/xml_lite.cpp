// A minimal XML reader for CCSDS messages; see sim/xml_lite.hpp.
#include "sim/xml_lite.hpp"

#include <cctype>
#include <stdexcept>

namespace tiltops::sim {
namespace {

constexpr int kMaxDepth = 32;

bool NameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; }
bool NameChar(char c) {
  return NameStart(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
}
bool Space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && Space(s[b])) ++b;
  while (e > b && Space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

class Parser {
 public:
  Parser(std::string_view text, std::string source) : t_(text), source_(std::move(source)) {}

  XmlElement Document() {
    SkipMisc();
    if (AtEnd()) Fail(line_, "(document)", "has no root element");
    if (t_.substr(p_, 9) == "<!DOCTYPE") Fail(line_, "<!DOCTYPE>", "is not supported (no DTDs in a CCSDS message)");
    XmlElement root = Element(0);
    SkipMisc();
    if (!AtEnd()) Fail(line_, "<" + root.name + ">", "is followed by more content: a document has one root element");
    return root;
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& what, const std::string& why) const {
    throw std::invalid_argument(source_ + ":" + std::to_string(line) + ": " + what + " " + why);
  }
  bool AtEnd() const { return p_ >= t_.size(); }
  bool StartsWith(std::string_view s) const { return t_.substr(p_, s.size()) == s; }
  void Advance(std::size_t n) {
    for (std::size_t k = 0; k < n && p_ < t_.size(); ++k) line_ += t_[p_++] == '\n' ? 1 : 0;
  }
  void SkipSpace() {
    while (!AtEnd() && Space(t_[p_])) Advance(1);
  }
  // Skips up to and past `end`; `what` names the construct for the message.
  void SkipPast(std::string_view end, const std::string& what) {
    const int start = line_;
    const std::size_t at = t_.find(end, p_);
    if (at == std::string_view::npos) Fail(start, what, "is never closed (no \"" + std::string(end) + "\")");
    Advance(at + end.size() - p_);
  }
  // Whitespace, comments and processing instructions (the declaration) between elements.
  void SkipMisc() {
    while (true) {
      SkipSpace();
      if (StartsWith("<!--")) {
        SkipPast("-->", "<!-- comment");
      } else if (StartsWith("<?")) {
        SkipPast("?>", "<? processing instruction");
      } else {
        return;
      }
    }
  }
  std::string Name(const std::string& context) {
    if (AtEnd() || !NameStart(t_[p_])) Fail(line_, context, "needs an element or attribute name here");
    const std::size_t b = p_;
    while (!AtEnd() && NameChar(t_[p_])) Advance(1);
    return std::string(t_.substr(b, p_ - b));
  }
  // Character data with entities decoded, up to the next '<' (or, in an attribute, the quote).
  void Data(std::string& out, char stop, const std::string& context) {
    while (!AtEnd() && t_[p_] != stop && !(stop != '<' && t_[p_] == '<')) {
      if (t_[p_] != '&') {
        out += t_[p_];
        Advance(1);
        continue;
      }
      const std::size_t semi = t_.find(';', p_);
      if (semi == std::string_view::npos || semi - p_ > 10) Fail(line_, context, "has a '&' that starts no entity");
      const std::string ent(t_.substr(p_ + 1, semi - p_ - 1));
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() >= 2 && ent[0] == '#') {
        const bool hex = ent[1] == 'x';
        long code = 0;
        try {
          code = std::stol(ent.substr(hex ? 2 : 1), nullptr, hex ? 16 : 10);
        } catch (const std::exception&) {
          code = -1;
        }
        if (code < 9 || code > 126) Fail(line_, context, "has the character reference &" + ent + "; (only ASCII here)");
        out += static_cast<char>(code);
      } else {
        Fail(line_, context, "has the unknown entity &" + ent + ";");
      }
      Advance(semi + 1 - p_);
    }
  }

  XmlElement Element(int depth) {
    if (depth > kMaxDepth) Fail(line_, "(element)", "nests deeper than " + std::to_string(kMaxDepth) + " levels");
    XmlElement e;
    e.line = line_;
    Advance(1);  // '<'
    e.name = Name("'<'");
    const std::string tag = "<" + e.name + ">";
    while (true) {
      const bool spaced = !AtEnd() && Space(t_[p_]);
      SkipSpace();
      if (AtEnd()) Fail(e.line, tag, "is never closed (the file ends inside its start tag)");
      if (StartsWith("/>")) {
        Advance(2);
        return e;
      }
      if (t_[p_] == '>') {
        Advance(1);
        break;
      }
      if (!spaced) Fail(line_, tag, "needs a space before an attribute");
      const std::string key = Name(tag);
      SkipSpace();
      if (AtEnd() || t_[p_] != '=') Fail(line_, tag, "attribute " + key + " needs '=' and a quoted value");
      Advance(1);
      SkipSpace();
      if (AtEnd() || (t_[p_] != '"' && t_[p_] != '\'')) Fail(line_, tag, "attribute " + key + " needs a quoted value");
      const char q = t_[p_];
      Advance(1);
      std::string value;
      Data(value, q, tag + " attribute " + key);
      if (AtEnd() || t_[p_] != q) Fail(line_, tag, "attribute " + key + " is never closed (no " + std::string(1, q) + ")");
      Advance(1);
      if (e.Attribute(key) != nullptr) Fail(line_, tag, "has the attribute " + key + " twice");
      e.attributes.emplace_back(key, value);
    }
    std::string text;
    while (true) {
      if (AtEnd()) Fail(e.line, tag, "is never closed (no </" + e.name + ">)");
      if (StartsWith("</")) {
        const int at = line_;
        Advance(2);
        const std::string end = Name("'</'");
        SkipSpace();
        if (AtEnd() || t_[p_] != '>') Fail(at, "</" + end + ">", "is not closed by '>'");
        Advance(1);
        if (end != e.name) {
          Fail(at, "</" + end + ">", "closes " + tag + " (opened on line " + std::to_string(e.line) + ")");
        }
        e.text = Trim(text);
        return e;
      }
      if (StartsWith("<!--")) {
        SkipPast("-->", "<!-- comment");
      } else if (StartsWith("<![CDATA[")) {
        Advance(9);
        const std::size_t end = t_.find("]]>", p_);
        if (end == std::string_view::npos) Fail(line_, "<![CDATA[", "is never closed");
        text += std::string(t_.substr(p_, end - p_));
        Advance(end + 3 - p_);
      } else if (StartsWith("<?")) {
        SkipPast("?>", "<? processing instruction");
      } else if (t_[p_] == '<') {
        e.children.push_back(Element(depth + 1));
      } else {
        Data(text, '<', tag);
      }
    }
  }

  std::string_view t_;
  std::string source_;
  std::size_t p_ = 0;
  int line_ = 1;
};

}  // namespace

const std::string* XmlElement::Attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

XmlElement ParseXml(std::string_view text, const std::string& source) { return Parser(text, source).Document(); }

}  // namespace tiltops::sim
