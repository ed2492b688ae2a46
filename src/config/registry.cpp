#include "config/registry.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <fmt/format.h>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "common/diagnostics.h"

namespace canyon::config {
namespace {

double parseDouble(const std::string& key, const std::string& v) {
  double d = 0.0;
  const char* end = v.data() + v.size();
  auto [p, ec] = std::from_chars(v.data(), end, d);
  if (ec != std::errc() || p != end) throw UsageError(fmt::format("config key '{}': '{}' is not a number", key, v));
  return d;
}

int parseInt(const std::string& key, const std::string& v) {
  int i = 0;
  const char* end = v.data() + v.size();
  auto [p, ec] = std::from_chars(v.data(), end, i);
  if (ec != std::errc() || p != end) throw UsageError(fmt::format("config key '{}': '{}' is not an integer", key, v));
  return i;
}

bool parseBool(const std::string& key, const std::string& v) {
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  throw UsageError(fmt::format("config key '{}': '{}' is not a boolean (true/false)", key, v));
}

std::vector<std::string> splitList(const std::string& v) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : v) {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::string joinList(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::string formatDouble(double d) {
  std::string s = fmt::format("{}", d);
  return s;
}

void flatten(const YAML::Node& n, const std::string& prefix, Registry& r, const std::string& file) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      flatten(kv.second, prefix.empty() ? k : prefix + "." + k, r, file);
    }
  } else if (n.IsSequence()) {
    std::vector<std::string> items;
    for (const auto& item : n) {
      if (!item.IsScalar()) throw UsageError(fmt::format("{}: key '{}': list items must be scalars", file, prefix));
      items.push_back(item.as<std::string>());
    }
    r.set(prefix, joinList(items));
  } else if (n.IsScalar()) {
    r.set(prefix, n.as<std::string>());
  } else if (n.IsNull()) {
    r.set(prefix, "");
  }
}

}  // namespace

void Registry::add(const std::string& key, double& field, std::string unit, std::string description) {
  entries_.push_back({key, std::move(unit), std::move(description),
                      [&field, key](const std::string& v) { field = parseDouble(key, v); },
                      [&field] { return formatDouble(field); }});
}

void Registry::add(const std::string& key, int& field, std::string unit, std::string description) {
  entries_.push_back({key, std::move(unit), std::move(description),
                      [&field, key](const std::string& v) { field = parseInt(key, v); },
                      [&field] { return std::to_string(field); }});
}

void Registry::add(const std::string& key, bool& field, std::string description) {
  entries_.push_back({key, "", std::move(description),
                      [&field, key](const std::string& v) { field = parseBool(key, v); },
                      [&field] { return std::string(field ? "true" : "false"); }});
}

void Registry::add(const std::string& key, std::string& field, std::string description,
                   std::vector<std::string> allowed) {
  std::string desc = std::move(description);
  if (!allowed.empty()) desc += " (" + joinList(allowed) + ")";
  entries_.push_back({key, "", desc,
                      [&field, key, allowed](const std::string& v) {
                        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
                          throw UsageError(fmt::format("config key '{}': '{}' is not one of {}", key, v, joinList(allowed)));
                        field = v;
                      },
                      [&field] { return field; }});
}

void Registry::add(const std::string& key, std::vector<std::string>& field, std::string description) {
  entries_.push_back({key, "", std::move(description),
                      [&field](const std::string& v) { field = splitList(v); },
                      [&field] { return joinList(field); }});
}

void Registry::addCustom(Entry e) { entries_.push_back(std::move(e)); }

Entry* Registry::find(const std::string& key) {
  auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
  return it == entries_.end() ? nullptr : &*it;
}

const Entry* Registry::find(const std::string& key) const {
  auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
  return it == entries_.end() ? nullptr : &*it;
}

bool Registry::has(const std::string& key) const { return find(key) != nullptr; }

void Registry::set(const std::string& key, const std::string& value) {
  Entry* e = find(key);
  if (!e) throw UsageError(fmt::format("unknown configuration key '{}' (see --print-config)", key));
  e->set(value);
}

void Registry::setAssignment(const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError(fmt::format("--set expects KEY=VALUE, got '{}'", a));
  set(a.substr(0, eq), a.substr(eq + 1));
}

std::string Registry::get(const std::string& key) const {
  const Entry* e = find(key);
  if (!e) throw UsageError(fmt::format("unknown configuration key '{}'", key));
  return e->get();
}

void Registry::applyYamlString(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& ex) {
    throw InputError(name, static_cast<std::size_t>(ex.mark.line + 1), "YAML: " + ex.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw InputError(name, 1, "configuration must be a YAML map of keys");
  try {
    flatten(root, "", *this, name);
  } catch (const UsageError& e) {
    throw InputError(name, 0, e.what());
  }
}

void Registry::applyYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  applyYamlString(ss.str(), path);
}

std::string Registry::dump() const {
  std::string out;
  std::string section;
  for (const auto& e : entries_) {
    const auto dot = e.key.find('.');
    const std::string sec = dot == std::string::npos ? "" : e.key.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? e.key : e.key.substr(dot + 1);
    if (sec != section) {
      section = sec;
      if (!sec.empty()) out += sec + ":\n";
    }
    std::string value = e.get();
    if (value.empty() || value.find_first_of(":#,") != std::string::npos) value = "\"" + value + "\"";
    const std::string unit = e.unit.empty() ? "" : "[" + e.unit + "] ";
    out += fmt::format("{}{}: {}  # {}{}\n", sec.empty() ? "" : "  ", leaf, value, unit, e.description);
  }
  return out;
}

}  // namespace canyon::config
