// Facts about the stations' wire format (station/protocol.hpp, canvas_codec.hpp): a message
// reassembles from pieces of any size; a length beyond the bound, a body that is not a JSON
// object, garbage: the reader is broken (its station closed), never waiting for 100 MiB; a
// frame carries only the rows that changed and redraws the same screen at the station.
#include "station/protocol.hpp"

#include <gtest/gtest.h>

#include <string>

#include "station/canvas_codec.hpp"

namespace tiltops::station {
namespace {

std::string Header(std::uint32_t n) {
  return {static_cast<char>(n >> 24), static_cast<char>((n >> 16) & 0xff), static_cast<char>((n >> 8) & 0xff),
          static_cast<char>(n & 0xff)};
}

TEST(StationProtocol, MessagesReassembleFromPiecesOfAnySize) {
  const std::string bytes = EncodeMessage({{"type", "key"}, {"key", 32}}) + EncodeMessage({{"type", "size"}, {"width", 80}});
  EXPECT_EQ(bytes.substr(0, 4), Header(static_cast<std::uint32_t>(std::string(R"({"key":32,"type":"key"})").size())));
  MessageReader r;
  int got = 0;
  for (const char c : bytes) {  // one byte at a time
    r.Feed(std::string_view(&c, 1));
    while (auto m = r.Next()) {
      ++got;
      EXPECT_TRUE(m->contains("type"));
    }
  }
  EXPECT_EQ(got, 2);
  EXPECT_FALSE(r.broken());
  EXPECT_EQ(r.buffered(), 0u);
}

TEST(StationProtocol, ALengthBeyondTheBoundBreaksTheReaderAtOnce) {
  for (const std::uint32_t n : {static_cast<std::uint32_t>(kMaxMessageBytes + 1), 100u << 20, 0xffffffffu}) {
    MessageReader r;
    r.Feed(Header(n));
    EXPECT_FALSE(r.Next());
    EXPECT_TRUE(r.broken()) << n;
    EXPECT_NE(r.error().find("beyond"), std::string::npos) << r.error();
  }
  MessageReader exact;  // the bound itself is a length a reader waits for
  exact.Feed(Header(static_cast<std::uint32_t>(kMaxMessageBytes)));
  EXPECT_FALSE(exact.Next());
  EXPECT_FALSE(exact.broken());
  EXPECT_THROW(EncodeMessage({{"type", "x"}, {"pad", std::string(kMaxMessageBytes, 'a')}}), std::length_error);
}

TEST(StationProtocol, GarbageAndNonObjectsBreakTheReader) {
  const std::string bodies[] = {"not json", "[1,2]", R"({"no":"type"})", R"({"type":7})"};
  for (const std::string& body : bodies) {
    MessageReader r;
    r.Feed(Header(static_cast<std::uint32_t>(body.size())) + body);
    EXPECT_FALSE(r.Next());
    EXPECT_TRUE(r.broken()) << body;
  }
  MessageReader http;  // "GET " read as a length: 1.2 GB
  http.Feed("GET / HTTP/1.1\r\n\r\n");
  EXPECT_FALSE(http.Next());
  EXPECT_TRUE(http.broken());
}

TEST(StationProtocol, FieldsAreCheckedAndNamed) {
  const nlohmann::json m = {{"type", "size"}, {"width", 5000}, {"height", "x"}};
  try {
    IntField(m, "width", 1, 400);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"width\" must be from 1 to 400, got 5000"), std::string::npos) << e.what();
  }
  EXPECT_THROW(IntField(m, "height", 1, 200), std::invalid_argument);
  EXPECT_THROW(StringField(m, "role"), std::invalid_argument);
}

TEST(StationCanvasCodec, AFrameCarriesTheChangedRowsAndRedrawsTheSameScreen) {
  console::Canvas a(30, 4);
  a.Put(0, 0, "‖ PAUSED", console::Style::kWarn);
  a.Put(10, 0, "roll 0.012°", console::Style::kEst);
  a.Put(0, 2, "⠿⠿ chart", console::Style::kRef);
  const nlohmann::json first = EncodeFrame(a, nullptr);
  EXPECT_TRUE(first["full"].get<bool>());
  EXPECT_EQ(first["rows"].size(), 4u);
  console::Canvas shown(1, 1);
  ApplyFrame(first, shown);
  ASSERT_EQ(shown.width(), 30);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 30; ++x) ASSERT_EQ(shown.at(x, y), a.at(x, y)) << x << "," << y;
  }
  console::Canvas b = a;
  b.Put(0, 3, "ALARM", console::Style::kAlarm);
  const nlohmann::json diff = EncodeFrame(b, &a);
  EXPECT_FALSE(diff["full"].get<bool>());
  ASSERT_EQ(diff["rows"].size(), 1u);
  EXPECT_EQ(diff["rows"][0][0], 3);
  ApplyFrame(diff, shown);
  EXPECT_EQ(shown.Text(), b.Text());
  EXPECT_EQ(EncodeFrame(b, &b)["rows"].size(), 0u) << "nothing changed: nothing sent";
}

// The host writes a frame's JSON by hand (canvas_codec.cpp): what JSON must escape (the
// quote, the backslash, every control character) and what is not a character at all (a
// surrogate, a code point past U+10FFFF) still parse back as the screen the station draws
// (which makes a control character a blank, as the host's own canvas does).
TEST(StationCanvasCodec, EveryCellSurvivesTheHandWrittenJson) {
  console::Canvas a(48, 2);
  for (int x = 0; x < 32; ++x) a.PutChar(x, 0, static_cast<char32_t>(x), static_cast<console::Style>(x % 3));
  const std::u32string odd = U"\"\\/\x7f\u00e9\u2016\U0001F6F0";
  for (size_t i = 0; i < odd.size(); ++i) a.PutChar(static_cast<int>(i), 1, odd[i], console::Style::kWarn);
  a.PutChar(20, 1, static_cast<char32_t>(0xd800));
  a.PutChar(21, 1, static_cast<char32_t>(0x110000));
  int rows = -1;
  const std::string text = EncodeFrameText(a, nullptr, &rows);
  EXPECT_EQ(rows, 2);
  for (const char c : text) EXPECT_GE(static_cast<unsigned char>(c), 0x20u) << "a raw control character on the wire";
  const nlohmann::json frame = nlohmann::json::parse(text);  // throws on anything that is not JSON
  console::Canvas shown(1, 1);
  ApplyFrame(frame, shown);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 48; ++x) {
      const bool not_a_char = y == 1 && (x == 20 || x == 21);
      char32_t want = not_a_char ? U'\ufffd' : a.at(x, y).ch;
      if (want < 0x20) want = U' ';  // the station's canvas never holds a control character
      EXPECT_EQ(shown.at(x, y).ch, want) << x << "," << y;
      EXPECT_EQ(shown.at(x, y).style, a.at(x, y).style) << x << "," << y;
    }
  }
}

TEST(StationCanvasCodec, AMalformedFrameIsRefusedWithTheField) {
  console::Canvas c(1, 1);
  const nlohmann::json bad[] = {
      {{"type", "frame"}, {"width", 0}, {"height", 5}, {"full", true}, {"rows", nlohmann::json::array()}},
      {{"type", "frame"}, {"width", 5}, {"height", 5}, {"full", true}, {"rows", {{9, nlohmann::json::array()}}}},
      {{"type", "frame"}, {"width", 5}, {"height", 5}, {"full", true}, {"rows", {{0, {{99, "x"}}}}}},
      {{"type", "frame"}, {"width", 5}, {"height", 5}, {"rows", nlohmann::json::array()}},
  };
  for (const nlohmann::json& f : bad) EXPECT_THROW(ApplyFrame(f, c), std::invalid_argument) << f.dump();
}

}  // namespace
}  // namespace tiltops::station
