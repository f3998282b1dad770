// The reference pages tiltops prints about itself (`tiltops help api|scenario|commands|
// instructor`, and docs/*.md, which are that output): one writer for both forms, so a page's
// generator says what it documents once. Plain text is wrapped for an 80-column terminal;
// markdown is written for GitHub (docs/procedures.md, docs/scenarios.md, docs/commands.md).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tiltops::util {

inline constexpr std::size_t kDocWidth = 80;

// Columns text takes on a terminal: UTF-8 code points, combining marks (U+0300-U+036F) none.
std::size_t DisplayWidth(std::string_view text);
// text (one paragraph: its blanks and newlines are word breaks) as lines of at most `width`
// columns (a longer word stays whole), each starting with `indent` blanks.
std::vector<std::string> WrapWords(std::string_view text, std::size_t width, std::size_t indent);

class DocWriter {
 public:
  explicit DocWriter(bool markdown) : markdown_(markdown) {}
  bool markdown() const { return markdown_; }

  // level 1: the page's title; 2: a section; 3: a subsection.
  void Heading(int level, std::string_view text);
  void Paragraph(std::string_view text);
  // One documented thing: its name or syntax (`term`, set in code) and what it is.
  void Entry(std::string_view term, std::string_view text);
  // Lines shown as they are (examples, syntax): a code block in markdown, indented in text.
  void Code(const std::vector<std::string>& lines);
  // A table: a header and rows of the same width (the first cell is set in code). In text
  // each row is an entry: the first cell, the middle ones on a line, then the last.
  void Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

  const std::string& str() const { return out_; }

 private:
  void Gap();
  bool markdown_;
  bool in_list_ = false;  // the last thing written was an Entry (markdown: no blank line between)
  std::string out_;
};

}  // namespace tiltops::util
