#include "common/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

namespace cohelm::config {
namespace {

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string where_of(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + ": " + key;
}

double as_number(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw ConfigError(where + ": expected a number");
  const std::string s = n.Scalar();
  try {
    std::size_t pos = 0;
    const double v = std::stod(s, &pos);
    if (pos != s.size()) throw ConfigError(where + ": '" + s + "' is not a number");
    return v;
  } catch (const std::logic_error&) {
    throw ConfigError(where + ": '" + s + "' is not a number");
  }
}

int64_t as_integer(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw ConfigError(where + ": expected an integer");
  const std::string s = n.Scalar();
  try {
    std::size_t pos = 0;
    const long long v = std::stoll(s, &pos, 10);
    if (pos != s.size()) throw ConfigError(where + ": '" + s + "' is not an integer");
    return v;
  } catch (const std::logic_error&) {
    throw ConfigError(where + ": '" + s + "' is not an integer");
  }
}

void flatten(const YAML::Node& n, const std::string& prefix,
             std::vector<std::pair<std::string, YAML::Node>>& out, const std::string& source) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      flatten(it->second, prefix.empty() ? k : prefix + "." + k, out, source);
    }
  } else if (n.IsNull() && prefix.empty()) {
    // An empty document configures nothing.
  } else {
    if (prefix.empty()) throw ConfigError(source + ": the document must be a map of keys");
    out.emplace_back(prefix, n);
  }
}

}  // namespace

void Binder::add(Entry e) {
  for (const Entry& x : entries_) {
    if (x.key == e.key) throw std::logic_error("config key described twice: " + e.key);
  }
  entries_.push_back(std::move(e));
}

const Entry* Binder::find(const std::string& key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

void Binder::number(const std::string& key, double& field, double min, double max, bool open_min,
                    const std::string& unit, const std::string& doc) {
  double* f = &field;
  const std::string range = (open_min ? "(" : "[") + fmt_num(min) + ", " + fmt_num(max) + "]";
  add({key, "number", range, unit, doc, fmt_num(field),
       [f, min, max, open_min, range, key](const YAML::Node& n, const std::string& where) {
         const std::string w = where_of(where, key);
         const double v = as_number(n, w);
         if (!std::isfinite(v) || v < min || (open_min && v <= min) || v > max)
           throw ConfigError(w + ": " + fmt_num(v) + " is out of range " + range);
         *f = v;
       }});
}

void Binder::num(const std::string& key, double& field, double min, double max, const std::string& unit,
                 const std::string& doc) {
  number(key, field, min, max, false, unit, doc);
}

void Binder::positive(const std::string& key, double& field, double max, const std::string& unit,
                      const std::string& doc) {
  number(key, field, 0.0, max, true, unit, doc);
}

void Binder::integer(const std::string& key, int64_t& field, int64_t min, int64_t max,
                     const std::string& unit, const std::string& doc) {
  int64_t* f = &field;
  add({key, "integer", "[" + std::to_string(min) + ", " + std::to_string(max) + "]", unit, doc,
       std::to_string(field), [f, min, max, key](const YAML::Node& n, const std::string& where) {
         const std::string w = where_of(where, key);
         const int64_t v = as_integer(n, w);
         if (v < min || v > max)
           throw ConfigError(w + ": " + std::to_string(v) + " is out of range [" + std::to_string(min) +
                             ", " + std::to_string(max) + "]");
         *f = v;
       }});
}

void Binder::integer(const std::string& key, int& field, int min, int max, const std::string& unit,
                     const std::string& doc) {
  int* f = &field;
  add({key, "integer", "[" + std::to_string(min) + ", " + std::to_string(max) + "]", unit, doc,
       std::to_string(field), [f, min, max, key](const YAML::Node& n, const std::string& where) {
         const std::string w = where_of(where, key);
         const int64_t v = as_integer(n, w);
         if (v < min || v > max)
           throw ConfigError(w + ": " + std::to_string(v) + " is out of range [" + std::to_string(min) +
                             ", " + std::to_string(max) + "]");
         *f = static_cast<int>(v);
       }});
}

void Binder::flag(const std::string& key, bool& field, const std::string& doc) {
  bool* f = &field;
  add({key, "boolean", "true or false", "", doc, field ? "true" : "false",
       [f, key](const YAML::Node& n, const std::string& where) {
         const std::string w = where_of(where, key);
         if (!n.IsScalar()) throw ConfigError(w + ": expected true or false");
         const std::string s = n.Scalar();
         if (s == "true") {
           *f = true;
         } else if (s == "false") {
           *f = false;
         } else {
           throw ConfigError(w + ": '" + s + "' is not true or false");
         }
       }});
}

void Binder::text(const std::string& key, std::string& field, const std::string& doc,
                  const std::vector<std::string>& allowed) {
  std::string* f = &field;
  std::string range = "any text";
  if (!allowed.empty()) {
    range = "one of:";
    for (const std::string& a : allowed) range += " " + a;
  }
  add({key, "string", range, "", doc, "\"" + field + "\"",
       [f, allowed, key](const YAML::Node& n, const std::string& where) {
         const std::string w = where_of(where, key);
         if (!n.IsScalar()) throw ConfigError(w + ": expected a string");
         const std::string s = n.Scalar();
         if (!allowed.empty()) {
           bool okv = false;
           for (const std::string& a : allowed) okv = okv || a == s;
           if (!okv) throw ConfigError(w + ": '" + s + "' is not allowed");
         }
         *f = s;
       }});
}

void apply_yaml(const Binder& b, const YAML::Node& root, const std::string& source) {
  std::vector<std::pair<std::string, YAML::Node>> leaves;
  flatten(root, "", leaves, source);
  for (const auto& [key, node] : leaves) {
    const Entry* e = b.find(key);
    if (e == nullptr) throw ConfigError(source + ": " + key + ": unknown key");
    e->apply(node, source);
  }
}

void apply_file(const Binder& b, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the file");
  } catch (const YAML::Exception& ex) {
    throw ConfigError(path + ": malformed YAML at line " + std::to_string(ex.mark.line + 1) + ": " + ex.msg);
  }
  apply_yaml(b, root, path);
}

void apply_overrides(const Binder& b, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + s + ": expected key=value");
    const std::string key = s.substr(0, eq);
    const Entry* e = b.find(key);
    if (e == nullptr) throw ConfigError("--set: " + key + ": unknown key");
    YAML::Node n;
    try {
      n = YAML::Load(s.substr(eq + 1));
    } catch (const YAML::Exception& ex) {
      throw ConfigError("--set: " + key + ": malformed value: " + ex.msg);
    }
    if (n.IsNull()) n = YAML::Node(std::string());
    e->apply(n, "--set");
  }
}

std::string documented_yaml(const Binder& b, const std::string& title) {
  // Emit nested maps in the order keys were described; siblings share their prefix.
  std::ostringstream os;
  os << "# " << title << "\n# Every key with its default; each comment gives range, unit and meaning.\n";
  std::vector<std::string> open;  // the currently open map path
  for (const Entry& e : b.entries()) {
    std::vector<std::string> parts;
    std::stringstream ss(e.key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      os << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    const std::size_t depth = parts.size() - 1;
    os << std::string(2 * depth, ' ') << parts.back() << ": " << e.default_text << "  # " << e.range;
    if (!e.unit.empty()) os << " " << e.unit;
    os << "; " << e.doc << "\n";
  }
  return os.str();
}

std::string markdown_table(const Binder& b) {
  std::ostringstream os;
  os << "| key | default | range | unit | meaning |\n|---|---|---|---|---|\n";
  for (const Entry& e : b.entries()) {
    os << "| `" << e.key << "` | " << e.default_text << " | " << e.range << " | " << e.unit << " | " << e.doc
       << " |\n";
  }
  return os.str();
}

std::string find_deploy_file(const std::string& subdir, const std::string& name_or_path,
                             std::string& searched) {
  namespace fs = std::filesystem;
  std::vector<fs::path> names{name_or_path};
  if (!fs::path(name_or_path).has_extension()) names.insert(names.begin(), fs::path(name_or_path + ".yaml"));

  std::vector<fs::path> bases{fs::path()};
  if (!fs::path(name_or_path).is_absolute()) {
    if (const char* src = std::getenv("COHELM_SOURCE_DIR"); src != nullptr && *src != '\0') {
      bases.push_back(fs::path(src) / "deploy" / subdir);
    }
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) bases.push_back(exe.parent_path() / ".." / ".." / "deploy" / subdir);
  }
  searched.clear();
  for (const fs::path& base : bases) {
    for (const fs::path& n : names) {
      const fs::path cand = (base / n).lexically_normal();
      std::error_code ec;
      if (fs::is_regular_file(cand, ec)) return cand.string();
      searched += (searched.empty() ? "" : ", ") + cand.string();
    }
  }
  return {};
}

}  // namespace cohelm::config
