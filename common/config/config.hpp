// Validated configuration: a service describes its `struct Config` once, key by key, with
// range, unit and meaning; this loads YAML into it, applies `--set key=value` overrides,
// and rejects unknown keys, wrong types and out-of-range values with a ConfigError that
// names the file and the key (services exit with status 2 on it). The same description
// prints the documented default file (`--print-config`).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/key_error.hpp"

namespace YAML {
class Node;
}

namespace cohelm::config {

/// Exit status of a service whose configuration is rejected.
inline constexpr int kExitConfigError = 2;

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One described key. Public so that tools can list and document keys.
struct Entry {
  std::string key;           ///< dotted path, e.g. "gains.k2"
  std::string type;          ///< "number", "integer", "boolean", "string"
  std::string range;         ///< human-readable range, e.g. "[0, 100]" or "one of: a, b"
  std::string unit;          ///< unit, "1" when dimensionless, "" for strings and flags
  std::string doc;           ///< meaning
  std::string default_text;  ///< the value before loading, as YAML
  std::function<void(const YAML::Node&, const std::string& where)> apply;
};

/// Collects the description of a Config. Not thread-safe; used during set-up only.
class Binder {
 public:
  void num(const std::string& key, double& field, double min, double max, const std::string& unit,
           const std::string& doc);
  /// A number in (0, max]: a lower bound open at zero.
  void positive(const std::string& key, double& field, double max, const std::string& unit,
                const std::string& doc);
  void integer(const std::string& key, int64_t& field, int64_t min, int64_t max, const std::string& unit,
               const std::string& doc);
  void integer(const std::string& key, int& field, int min, int max, const std::string& unit,
               const std::string& doc);
  void flag(const std::string& key, bool& field, const std::string& doc);
  /// A string; when `allowed` is not empty the value must be one of them.
  void text(const std::string& key, std::string& field, const std::string& doc,
            const std::vector<std::string>& allowed = {});

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;

 private:
  void number(const std::string& key, double& field, double min, double max, bool open_min,
              const std::string& unit, const std::string& doc);
  void add(Entry e);
  std::vector<Entry> entries_;
};

/// Applies a YAML document (nested maps; leaves are the described keys) to the bound
/// fields. `source` names it in errors. Throws ConfigError.
void apply_yaml(const Binder& b, const YAML::Node& root, const std::string& source);
/// Applies a file. Throws ConfigError (also when it cannot be read or parsed).
void apply_file(const Binder& b, const std::string& path);
/// Applies "key=value" overrides (value parsed as a YAML scalar). Throws ConfigError.
void apply_overrides(const Binder& b, const std::vector<std::string>& sets);

/// A YAML document listing every key with its default, range, unit and meaning as comments.
std::string documented_yaml(const Binder& b, const std::string& title);
/// A Markdown table of every key (for service READMEs).
std::string markdown_table(const Binder& b);

/// Loads a Config: defaults from its member initialisers, then the file (if not empty),
/// then the overrides. describe(b, cfg) must bind every field.
template <class Config>
Config load(const std::string& file, const std::vector<std::string>& sets,
            void (*describe)(Binder&, Config&)) {
  Config cfg{};
  Binder b;
  describe(b, cfg);
  if (!file.empty()) apply_file(b, file);
  apply_overrides(b, sets);
  return cfg;
}

/// Finds a file shipped under deploy/<subdir>/ (scenarios, camera calibrations): name_or_path
/// as given (relative to the working directory, or absolute), then, unless absolute,
/// $COHELM_SOURCE_DIR/deploy/<subdir>/ and <executable>/../../deploy/<subdir>/; a name
/// without extension is tried with ".yaml" first. Empty when none exists; `searched` then
/// lists every candidate (comma-separated).
std::string find_deploy_file(const std::string& subdir, const std::string& name_or_path,
                             std::string& searched);

}  // namespace cohelm::config
