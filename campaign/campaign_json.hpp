// Reading back the JSON files a campaign writes (DIR/campaign.json, runs/<id>/run.json,
// runs/<id>/summary.json): every field through one accessor that names the file and the
// field and what was expected, never a JSON library exception.
//   "runs/0003/summary.json: field performance.wall_s: expected a number, got string \"x\""
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace tiltops::campaign {

// The parsed file. Throws std::invalid_argument "PATH: unreadable: ..." when it cannot be
// opened, is empty, is not JSON (with the parse error's position: a half-written file) or
// is not a JSON object.
nlohmann::json ReadJsonObject(const std::string& path);

// A view of one object of a file (which must outlive it): each accessor checks the type
// and names file and field.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string file, std::string where = "");

  bool Has(const std::string& key) const;
  const nlohmann::json& Any(const std::string& key) const;  // present, any type
  std::string String(const std::string& key) const;
  double Number(const std::string& key) const;  // finite
  std::int64_t Integer(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  bool Boolean(const std::string& key) const;
  const nlohmann::json& Array(const std::string& key) const;
  JsonFields Object(const std::string& key) const;
  // Optional fields: the fallback when absent, an error when present with another type.
  std::string String(const std::string& key, const std::string& fallback) const;
  double Number(const std::string& key, double fallback) const;

  // For a value found by other means (a list entry): "FILE: field WHERE.KEY: expected ..."
  [[noreturn]] void Fail(const std::string& key, const std::string& expected, const nlohmann::json* got) const;
  std::string Field(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  const std::string& file() const { return file_; }
  const nlohmann::json& json() const { return j_; }

 private:
  const nlohmann::json& j_;
  std::string file_, where_;
};

// Checks every field of a campaign manifest that any reader uses (format, kind, metrics,
// parameters, bands, consistency, answers, slurm, a non-empty runs list of {id, index,
// seed, params}, inputs), so that what reads it later cannot meet a wrong type. Throws
// std::invalid_argument naming the file and the field.
void CheckManifest(const nlohmann::json& m, const std::string& path, const std::string& format);

}  // namespace tiltops::campaign
