// util/doc_text: the reference pages' writer. Wrapping counts columns (UTF-8 characters,
// combining marks none), never breaks a word, and keeps every word in order.
#include "util/doc_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tiltops::util {
namespace {

TEST(DocText, WidthCountsCharactersNotBytes) {
  EXPECT_EQ(DisplayWidth("abc"), 3u);
  EXPECT_EQ(DisplayWidth("N·m·s"), 5u);
  EXPECT_EQ(DisplayWidth("σψ²"), 3u);
  EXPECT_EQ(DisplayWidth("ψ̇_ref"), 5u);  // ψ + combining dot above: one column
}

TEST(DocText, WrapKeepsWordsAndWidth) {
  const std::string text = "γ*(t) = ψ̇_ref(t)/ω0 - φ_ref(t), deg: the pivot that holds the roll on its reference "
                           "with the momentum on the Earth's axis (the yaw tracking) and a_very_long_word_that_"
                           "cannot_be_broken_anywhere_at_all_in_this_line_of_text_here";
  std::string joined;
  for (const std::string& line : WrapWords(text, 40, 4)) {
    EXPECT_EQ(line.rfind("    ", 0), 0u) << line;
    if (line.find("a_very_long_word") == std::string::npos) {
      EXPECT_LE(DisplayWidth(line), 40u) << line;
    }
    joined += (joined.empty() ? "" : " ") + line.substr(4);
  }
  EXPECT_EQ(joined, text);
}

TEST(DocText, MarkdownAndTextOfOneTable) {
  DocWriter md(true), txt(false);
  for (DocWriter* w : {&md, &txt}) {
    w->Heading(1, "Title");
    w->Table({"field", "unit", "meaning"}, {{"a.b", "deg", "an angle | a pipe"}, {"c", "", "no unit"}});
  }
  EXPECT_NE(md.str().find("| `a.b` | deg | an angle \\| a pipe |"), std::string::npos) << md.str();
  EXPECT_NE(txt.str().find("Title\n=====\n"), std::string::npos) << txt.str();
  EXPECT_NE(txt.str().find("  a.b\n      deg\n      an angle | a pipe\n"), std::string::npos) << txt.str();
}

}  // namespace
}  // namespace tiltops::util
