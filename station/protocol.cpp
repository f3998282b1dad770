#include "station/protocol.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace tiltops::station {

std::string EncodeMessage(const nlohmann::json& message) { return EncodeMessageText(message.dump()); }

std::string EncodeMessageText(std::string_view body) {
  if (body.size() > kMaxMessageBytes) {
    throw std::length_error(fmt::format("a station message of {} bytes is beyond the {}-byte bound", body.size(),
                                        kMaxMessageBytes));
  }
  const auto n = static_cast<std::uint32_t>(body.size());
  std::string out;
  out.reserve(kHeaderBytes + body.size());
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((n >> shift) & 0xffu));
  out += body;
  return out;
}

void MessageReader::Feed(std::string_view bytes) {
  if (broken()) return;
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
  buffer_.append(bytes);
}

std::optional<nlohmann::json> MessageReader::Next() {
  if (broken() || buffered() < kHeaderBytes) return std::nullopt;
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < kHeaderBytes; ++i) n = (n << 8) | static_cast<unsigned char>(buffer_[start_ + i]);
  if (n > kMaxMessageBytes) {
    error_ = fmt::format("a message of {} bytes announced, beyond the {}-byte bound", n, kMaxMessageBytes);
    return std::nullopt;
  }
  if (buffered() < kHeaderBytes + n) return std::nullopt;
  const std::string_view body(buffer_.data() + start_ + kHeaderBytes, n);
  start_ += kHeaderBytes + n;
  if (start_ > (std::size_t{64} << 10) && start_ * 2 > buffer_.size()) {  // keep the buffer from growing
    buffer_.erase(0, start_);
    start_ = 0;
  }
  nlohmann::json m = nlohmann::json::parse(body, nullptr, false);
  if (m.is_discarded()) {
    error_ = fmt::format("a message of {} bytes that is not JSON", n);
    return std::nullopt;
  }
  if (!m.is_object() || !m.contains("type") || !m["type"].is_string()) {
    error_ = "a message that is not a JSON object with a string \"type\"";
    return std::nullopt;
  }
  return m;
}

int IntField(const nlohmann::json& message, const char* name, int lo, int hi) {
  const auto it = message.find(name);
  if (it == message.end() || !it->is_number_integer()) {
    throw std::invalid_argument(fmt::format("station message: \"{}\" must be an integer from {} to {}", name, lo, hi));
  }
  const auto v = it->get<long long>();
  if (v < lo || v > hi) {
    throw std::invalid_argument(fmt::format("station message: \"{}\" must be from {} to {}, got {}", name, lo, hi, v));
  }
  return static_cast<int>(v);
}

std::string StringField(const nlohmann::json& message, const char* name) {
  const auto it = message.find(name);
  if (it == message.end() || !it->is_string()) {
    throw std::invalid_argument(fmt::format("station message: \"{}\" must be a string", name));
  }
  return it->get<std::string>();
}

}  // namespace tiltops::station
