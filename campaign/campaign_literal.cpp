// The run's own scenario file and the Lua literals in it (see campaign_file.hpp): whatever
// a campaign's name or values hold, the file is one table of data.
#include <array>
#include <charconv>
#include <cmath>
#include <cctype>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "campaign/campaign_file.hpp"

namespace tiltops::campaign {
namespace {

std::string Number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

std::string ToLuaLiteral(const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) {
      throw std::invalid_argument("a value of " + Number(*d) + " has no Lua literal (a parameter must be finite)");
    }
    if (*d == 0.0 && std::signbit(*d)) return "-0.0";  // "-0" would read back as the integer 0
    return Number(*d);  // shortest round-trip form: reads back as exactly this double
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  // string.format("%q") rules: \ and " escaped, control characters (NUL included) as
  // decimal \ddd, every other byte as is. Nothing ends the literal early, whatever it holds
  // ("]]", quotes, newlines).
  std::string out = "\"";
  for (char ch : std::get<std::string>(v)) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\{:03d}", u);
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string ToLuaKey(const std::string& key) {
  static const std::set<std::string, std::less<>> kReserved = {
      "and", "break", "do", "else", "elseif", "end", "false", "for", "function", "goto", "if",
      "in", "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while"};
  bool name = !key.empty() && std::isdigit(static_cast<unsigned char>(key.front())) == 0 && kReserved.count(key) == 0;
  for (char ch : key) name = name && (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_');
  return name ? key : "[" + ToLuaLiteral(key) + "]";
}

std::string ToText(const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) return Number(*d);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

std::string DerivedScenarioSource(const Campaign& c, const RunSpec& run) {
  // Nest the dotted paths: { orbit = { i_deg = 2 }, control = { torquer = { ... } } }.
  struct Node {
    std::map<std::string, Node> children;
    std::string literal;
  };
  Node root;
  for (const auto& [path, value] : run.params) {
    Node* n = &root;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = path.find('.', start);
      n = &n->children[path.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    n->literal = ToLuaLiteral(value);
  }
  std::string comment_name;  // a comment ends at a line break: none may come from the name
  for (char ch : c.name) comment_name += static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f ? '?' : ch;
  std::string out = "-- campaign " + comment_name + ", run " + run.id + " (written by tiltops campaign; re-run with\n" +
                    "-- tiltops run" + (c.procedure.empty() ? "" : " PROCEDURE") + " --scenario scenario.lua --out DIR)\n";
  out += "return {\n  extends = " + ToLuaLiteral(c.scenario) + ",\n";
  out += "  name = " + ToLuaLiteral(c.name + "-" + run.id) + ",\n";
  if (run.has_seed) out += "  seed = " + std::to_string(run.seed) + ",\n";
  if (!c.duration.empty()) out += "  duration = " + ToLuaLiteral(c.duration) + ",\n";
  const std::function<void(const Node&, int)> emit = [&](const Node& n, int depth) {
    for (const auto& [key, child] : n.children) {
      out += std::string(static_cast<std::size_t>(2 * depth), ' ') + ToLuaKey(key) + " = ";
      if (child.children.empty()) {
        out += child.literal + ",\n";
      } else {
        out += "{\n";
        emit(child, depth + 1);
        out += std::string(static_cast<std::size_t>(2 * depth), ' ') + "},\n";
      }
    }
  };
  emit(root, 1);
  return out + "}\n";
}

}  // namespace tiltops::campaign
