// The stations' wire format (issue 29): each message is a 4-byte big-endian length and that
// many bytes of one JSON object, at most kMaxMessageBytes; the first a client sends is its
// hello, carrying kProtocolVersion. A reader that meets a length beyond the bound, or a body
// that is not a JSON object with a string "type", is broken for good: its station is closed.
//
//   client → host: {"type":"hello","version":1,"role":"operator","width":W,"height":H,"utf8":true}
//                  {"type":"key","key":K}            (console/keys.hpp codes)
//                  {"type":"size","width":W,"height":H}
//   host → client: {"type":"welcome","version":1,"role":R,"user":U,"station":S}
//                  {"type":"refused","message":M}    (then the host closes)
//                  {"type":"frame",...}             (canvas_codec.hpp)
//                  {"type":"bye","message":M}        (then the host closes)
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace tiltops::station {

inline constexpr int kProtocolVersion = 1;
inline constexpr std::size_t kMaxMessageBytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr std::size_t kHeaderBytes = 4;

// The bytes of one message. Throws std::length_error when the JSON text exceeds the bound.
std::string EncodeMessage(const nlohmann::json& message);
// The same for a message already written as JSON text (a frame: canvas_codec.hpp).
std::string EncodeMessageText(std::string_view body);

// Reassembles messages from a byte stream read in pieces of any size.
class MessageReader {
 public:
  void Feed(std::string_view bytes);
  // The next complete message, or nullopt (more bytes needed, or broken()).
  std::optional<nlohmann::json> Next();
  bool broken() const { return !error_.empty(); }
  const std::string& error() const { return error_; }  // why it broke
  std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  std::string buffer_;
  std::size_t start_ = 0;  // where the unread bytes begin
  std::string error_;
};

// The int field `name` of a message, within [lo, hi]; throws std::invalid_argument naming the
// field and what was expected.
int IntField(const nlohmann::json& message, const char* name, int lo, int hi);
std::string StringField(const nlohmann::json& message, const char* name);

}  // namespace tiltops::station
