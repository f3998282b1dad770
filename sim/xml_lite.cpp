// CCSDS XML read with expat into a tree; see sim/xml_lite.hpp.
#include "sim/xml_lite.hpp"

#include <expat.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace tiltops::sim {
namespace {

bool Space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool NameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.' ||
         static_cast<unsigned char>(c) >= 0x80;
}

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && Space(s[b])) ++b;
  while (e > b && Space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// At most 40 characters of a name or token from the document, for a message.
std::string Cut(std::string_view s) { return std::string(s.substr(0, 40)) + (s.size() > 40 ? "…" : ""); }

class Builder {
 public:
  Builder(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  XmlElement Parse() {
    if (text_.size() > kMaxXmlBytes) {
      throw std::invalid_argument(source_ + ": " + std::to_string(text_.size()) + " bytes: larger than the " +
                                  std::to_string(kMaxXmlBytes) + " bytes an XML message may have");
    }
    struct Free {
      void operator()(XML_Parser p) const { XML_ParserFree(p); }
    };
    // UTF-8 whatever the declaration says; no namespace processing (a prefix stays in the name).
    std::unique_ptr<XML_ParserStruct, Free> owner(XML_ParserCreate("UTF-8"));
    if (!owner) throw std::runtime_error(source_ + ": out of memory for the XML parser");
    p_ = owner.get();
    XML_SetUserData(p_, this);
    XML_SetElementHandler(p_, &Builder::Start, &Builder::End);
    XML_SetCharacterDataHandler(p_, &Builder::Chars);
    XML_SetStartDoctypeDeclHandler(p_, &Builder::Doctype);
    XML_SetEntityDeclHandler(p_, &Builder::EntityDecl);
    XML_SetExternalEntityRefHandler(p_, &Builder::ExternalEntity);
    XML_SetSkippedEntityHandler(p_, &Builder::SkippedEntity);
    XML_SetParamEntityParsing(p_, XML_PARAM_ENTITY_PARSING_NEVER);
#ifdef XML_DTD
    XML_SetBillionLaughsAttackProtectionMaximumAmplification(p_, 2.0f);
#endif
    const XML_Status status = XML_Parse(p_, text_.data(), static_cast<int>(text_.size()), XML_TRUE);
    if (!error_.empty()) throw std::invalid_argument(error_);
    if (status != XML_STATUS_OK) Expat();
    return std::move(root_);
  }

 private:
  int Line() const { return static_cast<int>(XML_GetCurrentLineNumber(p_)); }
  std::string Where(int line) const { return source_ + ":" + std::to_string(line) + ": "; }
  // Records the first refusal and stops expat (no exception crosses its C frames).
  void Stop(int line, const std::string& what) {
    if (error_.empty()) error_ = Where(line) + what;
    XML_StopParser(p_, XML_FALSE);
  }
  std::string Top() const { return stack_.empty() ? std::string("(document)") : "<" + stack_.back()->name + ">"; }

  static void Start(void* self, const XML_Char* name, const XML_Char** attrs) {
    auto* b = static_cast<Builder*>(self);
    if (!b->error_.empty()) return;
    const int line = b->Line();
    if (++b->count_ > kMaxXmlElements) {
      b->Stop(line, "<" + Cut(name) + "> is one element more than the " + std::to_string(kMaxXmlElements) +
                        " an XML message may have");
      return;
    }
    if (static_cast<int>(b->stack_.size()) >= kMaxXmlDepth) {
      b->Stop(line, "<" + Cut(name) + "> nests deeper than " + std::to_string(kMaxXmlDepth) + " levels");
      return;
    }
    XmlElement e;
    e.name = name;
    e.line = line;
    for (const XML_Char** a = attrs; a[0] != nullptr; a += 2) e.attributes.emplace_back(a[0], a[1]);
    XmlElement* at = nullptr;
    if (b->stack_.empty()) {
      b->root_ = std::move(e);
      at = &b->root_;
    } else {
      b->stack_.back()->children.push_back(std::move(e));
      at = &b->stack_.back()->children.back();  // stable: its parent gets no child while it is open
    }
    b->stack_.push_back(at);
    b->texts_.emplace_back();
  }
  static void End(void* self, const XML_Char* /*name*/) {
    auto* b = static_cast<Builder*>(self);
    if (!b->error_.empty() || b->stack_.empty()) return;
    b->stack_.back()->text = Trim(b->texts_.back());
    b->stack_.pop_back();
    b->texts_.pop_back();
  }
  static void Chars(void* self, const XML_Char* s, int len) {
    auto* b = static_cast<Builder*>(self);
    if (b->error_.empty() && !b->texts_.empty()) b->texts_.back().append(s, static_cast<std::size_t>(len));
  }
  static void Doctype(void* self, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    auto* b = static_cast<Builder*>(self);
    b->Stop(b->Line(), "<!DOCTYPE> is not supported (no DTDs or entity declarations in a CCSDS message)");
  }
  static void EntityDecl(void* self, const XML_Char* name, int, const XML_Char*, int, const XML_Char*,
                         const XML_Char*, const XML_Char*, const XML_Char*) {
    auto* b = static_cast<Builder*>(self);
    b->Stop(b->Line(), "<!ENTITY " + Cut(name ? name : "") + "> is not supported (no entity declarations)");
  }
  static int ExternalEntity(XML_Parser p, const XML_Char*, const XML_Char*, const XML_Char*, const XML_Char*) {
    auto* b = static_cast<Builder*>(XML_GetUserData(p));
    b->Stop(b->Line(), "an external entity is not supported");
    return XML_STATUS_ERROR;
  }
  static void SkippedEntity(void* self, const XML_Char* name, int) {
    auto* b = static_cast<Builder*>(self);
    b->Stop(b->Line(), b->Top() + " has the unknown entity &" + Cut(name ? name : "") + ";");
  }

  // expat's refusal, named by the construct at the place it stopped.
  [[noreturn]] void Expat() const {
    const XML_Error code = XML_GetErrorCode(p_);
    const int line = Line();
    const std::string why = XML_ErrorString(code);
    const long index = XML_GetCurrentByteIndex(p_);
    const std::size_t at = index < 0 ? text_.size() : std::min(static_cast<std::size_t>(index), text_.size());
    const std::string_view here = text_.substr(at);
    const auto name_at = [&](std::size_t from) {
      std::size_t e = from;
      while (e < text_.size() && NameChar(text_[e])) ++e;
      return Cut(text_.substr(from, e - from));
    };
    // The markup expat stopped in: the last '<' at or before the place, unless a '>' closed it.
    const std::size_t open = at < text_.size() && text_[at] == '<' ? at : text_.rfind('<', at);
    const bool in_markup = open != std::string_view::npos && (open == at || text_.find('>', open) >= at);
    const std::string_view markup = in_markup ? text_.substr(open) : std::string_view();
    std::string what;
    if (code == XML_ERROR_NO_ELEMENTS && !stack_.empty()) {
      what = Top() + " is never closed (the file ends first; opened on line " + std::to_string(stack_.back()->line) +
             ")";
    } else if (code == XML_ERROR_NO_ELEMENTS) {
      what = "(document) has no root element";
    } else if (code == XML_ERROR_UNCLOSED_CDATA_SECTION || here.substr(0, 9) == "<![CDATA[") {
      what = "<![CDATA[ is never closed (" + why + ")";
    } else if (here.substr(0, 4) == "<!--" || markup.substr(0, 4) == "<!--") {
      what = "<!-- comment is never closed or holds \"--\" (" + why + ")";
    } else if (markup.substr(0, 2) == "</") {
      what = "</" + name_at(open + 2) + ">";
      if (code == XML_ERROR_TAG_MISMATCH && !stack_.empty()) {
        what += " closes " + Top() + " (opened on line " + std::to_string(stack_.back()->line) + ")";
      } else {
        what += " " + why;
      }
    } else if (here.substr(0, 1) == "&") {
      const std::size_t semi = here.find(';');
      what = Top() + " has the unknown entity " +
             Cut(here.substr(0, semi == std::string_view::npos ? 1 : semi + 1)) + " (" + why + ")";
    } else if (markup.size() > 1 && NameChar(markup[1])) {
      // Inside a start tag (an attribute's fault), or at one (after the root): name the tag.
      what = "<" + name_at(open + 1) + "> " + why;
    } else if (code == XML_ERROR_JUNK_AFTER_DOC_ELEMENT) {
      what = "(document) has more content after its root element (" + why + ")";
    } else {
      what = Top() + " " + why;
    }
    if (code == XML_ERROR_JUNK_AFTER_DOC_ELEMENT) what += ": a document has one root element";
    throw std::invalid_argument(Where(line) + what);
  }

  std::string_view text_;
  const std::string& source_;
  XML_Parser p_ = nullptr;
  XmlElement root_;
  std::vector<XmlElement*> stack_;
  std::vector<std::string> texts_;  // the open elements' character data
  std::size_t count_ = 0;
  std::string error_;
};

}  // namespace

const std::string* XmlElement::Attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

XmlElement ParseXml(std::string_view text, const std::string& source) { return Builder(text, source).Parse(); }

}  // namespace tiltops::sim
