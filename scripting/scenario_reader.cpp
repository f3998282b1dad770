// The spelling suggester of scenario messages (scenario_reader.hpp).
#include "scripting/scenario_reader.hpp"

#include <limits>

namespace tiltops::scripting::scenario {

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::optional<std::string> Suggest(std::string_view word, const std::vector<std::string>& known) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& k : known) {
    // More than 2 apart in length is more than 2 edits: not worth the O(|a||b|) table.
    const std::size_t gap = word.size() > k.size() ? word.size() - k.size() : k.size() - word.size();
    if (gap > 2) continue;
    const std::size_t d = EditDistance(word, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  // Close enough to be a typo: at most 2 edits, and fewer than half the word.
  if (best && best_d <= 2 && 2 * best_d < std::max(word.size(), best->size())) return best;
  return std::nullopt;
}

}  // namespace tiltops::scripting::scenario

namespace tiltops::scripting::scenario {

FieldRecord& SchemaRecord::At(const std::string& path) {
  for (FieldRecord& f : fields) {
    if (f.path == path) return f;
  }
  fields.push_back(FieldRecord{});
  fields.back().path = path;
  return fields.back();
}

}  // namespace tiltops::scripting::scenario
