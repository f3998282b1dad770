// A rendered screen on the wire (issue 29): the host draws each station's screen into a
// console::Canvas and sends only the rows that changed since the last frame that station
// received (all of them at first and after a resize); each row is its runs of one style:
//   {"type":"frame","width":W,"height":H,"full":true|false,"rows":[[y,[[style,"text"],...]],...]}
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "console/canvas.hpp"

namespace tiltops::station {

// A station's screen at most: its largest frame (a style change at every cell) stays within
// the message bound.
inline constexpr int kMaxScreenWidth = 400, kMaxScreenHeight = 200;

// The frame that turns `before` into `now` (before null or of another size: every row), as
// the message's JSON text (what the host sends; `rows` set to how many it holds) and as a value.
std::string EncodeFrameText(const console::Canvas& now, const console::Canvas* before, int* rows = nullptr);
nlohmann::json EncodeFrame(const console::Canvas& now, const console::Canvas* before);
// Applies a frame to `canvas` (resized, cleared, for a full frame or a new size). Throws
// std::invalid_argument naming the field for a frame that does not fit the format.
void ApplyFrame(const nlohmann::json& frame, console::Canvas& canvas);

}  // namespace tiltops::station
