#include "util/doc_text.hpp"

#include <algorithm>

namespace tiltops::util {
namespace {

bool IsContinuation(unsigned char c) { return (c & 0xC0) == 0x80; }

// `|` inside a markdown table cell would end it.
std::string EscapeCell(std::string_view cell) {
  std::string out;
  for (const char c : cell) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

}  // namespace

std::size_t DisplayWidth(std::string_view text) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (IsContinuation(c)) continue;
    // U+0300..U+036F (combining diacritics) are 0xCC 0x80 .. 0xCD 0xAF: no column of their own.
    if ((c == 0xCC || (c == 0xCD && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) <= 0xAF))) continue;
    ++n;
  }
  return n;
}

std::vector<std::string> WrapWords(std::string_view text, std::size_t width, std::size_t indent) {
  std::vector<std::string> lines;
  const std::string pad(indent, ' ');
  std::string line;
  std::size_t used = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\n' && text[j] != '\t') ++j;
    if (j == i) break;
    const std::string_view word = text.substr(i, j - i);
    const std::size_t w = DisplayWidth(word);
    if (!line.empty() && indent + used + 1 + w > width) {
      lines.push_back(pad + line);
      line.clear();
      used = 0;
    }
    if (!line.empty()) {
      line += ' ';
      ++used;
    }
    line += word;
    used += w;
    i = j;
  }
  if (!line.empty()) lines.push_back(pad + line);
  return lines;
}

void DocWriter::Gap() {
  in_list_ = false;
  if (!out_.empty() && !out_.ends_with("\n\n")) out_ += '\n';
}

void DocWriter::Heading(int level, std::string_view text) {
  Gap();
  if (markdown_) {
    out_ += std::string(static_cast<std::size_t>(std::clamp(level, 1, 6)), '#') + " " + std::string(text) + "\n";
    return;
  }
  std::string plain(text);  // no markup on a terminal
  std::erase(plain, '`');
  out_ += plain + "\n";
  if (level <= 2) out_ += std::string(DisplayWidth(plain), level == 1 ? '=' : '-') + "\n";
}

void DocWriter::Paragraph(std::string_view text) {
  Gap();
  if (markdown_) {
    out_ += std::string(text) + "\n";
    return;
  }
  for (const std::string& l : WrapWords(text, kDocWidth, 0)) out_ += l + "\n";
}

void DocWriter::Entry(std::string_view term, std::string_view text) {
  if (!in_list_) Gap();
  in_list_ = true;
  if (markdown_) {
    out_ += "- `" + std::string(term) + "`" + (text.empty() ? "" : ": " + std::string(text)) + "\n";
    return;
  }
  out_ += "  " + std::string(term) + "\n";
  for (const std::string& l : WrapWords(text, kDocWidth, 6)) out_ += l + "\n";
}

void DocWriter::Code(const std::vector<std::string>& lines) {
  Gap();
  if (markdown_) out_ += "```\n";
  for (const std::string& l : lines) out_ += (markdown_ ? "" : "    ") + l + "\n";
  if (markdown_) out_ += "```\n";
}

void DocWriter::Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  Gap();
  if (markdown_) {
    std::string sep;
    for (const std::string& h : header) {
      out_ += "| " + EscapeCell(h) + " ";
      sep += "|---";
    }
    out_ += "|\n" + sep + "|\n";
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        out_ += "| " + (c == 0 && !row[c].empty() ? "`" + EscapeCell(row[c]) + "`" : EscapeCell(row[c])) + " ";
      }
      out_ += "|\n";
    }
    return;
  }
  // Text: the first cell, then the middle cells on one line ("; " between), then the last.
  for (const auto& row : rows) {
    if (row.empty()) continue;
    out_ += "  " + row[0] + "\n";
    std::string middle;
    for (std::size_t c = 1; c + 1 < row.size(); ++c) {
      if (!row[c].empty()) middle += (middle.empty() ? "" : "; ") + row[c];
    }
    for (const std::string& l : WrapWords(middle, kDocWidth, 6)) out_ += l + "\n";
    if (row.size() > 1) {
      for (const std::string& l : WrapWords(row.back(), kDocWidth, 6)) out_ += l + "\n";
    }
  }
}

}  // namespace tiltops::util
