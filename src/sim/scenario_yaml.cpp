#include "sim/scenario_yaml.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/diagnostics.h"
#include "sim/scenario_fields.h"

namespace canyon::sim {
namespace {

std::string quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string formatTime(const CalendarTime& c) {
  std::string sec = fmt::format("{:012.9f}", c.second);
  while (sec.back() == '0') sec.pop_back();
  if (sec.back() == '.') sec.pop_back();
  return fmt::format("{:04d}-{:02d}-{:02d} {:02d}:{:02d}:{}", c.year, c.month, c.day, c.hour, c.minute, sec);
}

bool parseTime(const std::string& s, CalendarTime& c) {
  std::string t = s;
  for (char& ch : t)
    if (ch == '/' || ch == 'T') ch = (ch == 'T') ? ' ' : '-';
  char extra = 0;
  const int n = std::sscanf(t.c_str(), "%d-%d-%d %d:%d:%lf%c", &c.year, &c.month, &c.day, &c.hour,
                            &c.minute, &c.second, &extra);
  return n == 6 && c.month >= 1 && c.month <= 12 && c.day >= 1 && c.day <= 31 && c.hour >= 0 &&
         c.hour < 24 && c.minute >= 0 && c.minute < 60 && c.second >= 0.0 && c.second < 61.0;
}

// ---- text of one value, shared by the writer and the docs table ----
std::string text(double d) { return fmt::format("{}", d); }
std::string text(int i) { return fmt::format("{}", i); }
std::string text(uint64_t u) { return fmt::format("{}", u); }
std::string text(bool b) { return b ? "true" : "false"; }
std::string text(const std::string& s) { return quote(s); }
std::string text(const CalendarTime& c) { return quote(formatTime(c)); }
std::string text(const Eigen::Vector3d& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); }
std::string text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + text(v[i]);
  return s + "]";
}
std::string text(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
  return s + "]";
}

// ---- reader ----
class Reader {
 public:
  Reader(const YAML::Node& root, std::string file) : file_(std::move(file)) { push(root, ""); }

  template <class T>
  void value(const char* key, T& field, const char*, const char*) {
    just_read_.clear();
    const YAML::Node n = child(key);
    if (!n) return;
    read(n, field, path(key));
    just_read_ = key;
  }

  template <class F>
  void section(const char* key, const char*, F fn) {
    just_read_.clear();
    const YAML::Node n = child(key);
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) fail(n, fmt::format("key '{}' must be a map", path(key)));
    push(n, path(key) + ".");
    fn();
    finish();
  }

  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char*, F fn) {
    just_read_.clear();
    const YAML::Node n = child(key);
    if (!n || n.IsNull()) return;
    if (!n.IsSequence()) fail(n, fmt::format("key '{}' must be a list", path(key)));
    items.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      const std::string p = fmt::format("{}[{}]", path(key), i);
      if (!item.IsMap()) fail(item, fmt::format("'{}' must be a map", p));
      T t{};
      push(item, p + ".");
      fn(t);
      finish();
      items.push_back(t);
    }
  }

  bool justRead(const char* key) const { return just_read_ == key; }

  /// Marks a key handled outside the visitor (e.g. `base`).
  void accept(const char* key) { stack_.back().used.insert(key); }

  /// Unknown keys of the current map.
  void finish() {
    const Level& l = stack_.back();
    for (const auto& kv : l.node) {
      const std::string k = kv.first.as<std::string>();
      if (!l.used.count(k)) fail(kv.first, fmt::format("unknown key '{}{}'", l.prefix, k));
    }
    stack_.pop_back();
  }

 private:
  struct Level {
    YAML::Node node;
    std::string prefix;
    std::set<std::string> used;
  };

  void push(const YAML::Node& n, std::string prefix) { stack_.push_back({n, std::move(prefix), {}}); }
  std::string path(const char* key) const { return stack_.back().prefix + key; }
  YAML::Node child(const char* key) {
    stack_.back().used.insert(key);
    const YAML::Node& map = stack_.back().node;
    return map[key];
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& reason) const {
    throw InputError(file_, static_cast<std::size_t>(n.Mark().line + 1), "scenario: " + reason);
  }

  template <class T>
  T as(const YAML::Node& n, const std::string& key, const char* what) const {
    if (!n.IsScalar()) fail(n, fmt::format("key '{}' must be {}", key, what));
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, fmt::format("key '{}' must be {}", key, what));
    }
  }

  void read(const YAML::Node& n, double& f, const std::string& k) const { f = as<double>(n, k, "a number"); }
  void read(const YAML::Node& n, int& f, const std::string& k) const { f = as<int>(n, k, "an integer"); }
  void read(const YAML::Node& n, uint64_t& f, const std::string& k) const {
    f = as<uint64_t>(n, k, "a non-negative integer");
  }
  void read(const YAML::Node& n, bool& f, const std::string& k) const { f = as<bool>(n, k, "true or false"); }
  void read(const YAML::Node& n, std::string& f, const std::string& k) const {
    f = as<std::string>(n, k, "a string");
  }
  void read(const YAML::Node& n, CalendarTime& f, const std::string& k) const {
    if (!parseTime(as<std::string>(n, k, "a string"), f))
      fail(n, fmt::format("key '{}' must be a time 'YYYY-MM-DD hh:mm:ss'", k));
  }
  void read(const YAML::Node& n, std::vector<double>& f, const std::string& k) const {
    if (!n.IsSequence()) fail(n, fmt::format("key '{}' must be a list of numbers", k));
    f.clear();
    for (std::size_t i = 0; i < n.size(); ++i) f.push_back(as<double>(n[i], k, "a list of numbers"));
  }
  void read(const YAML::Node& n, std::vector<std::string>& f, const std::string& k) const {
    if (!n.IsSequence()) fail(n, fmt::format("key '{}' must be a list of strings", k));
    f.clear();
    for (std::size_t i = 0; i < n.size(); ++i) f.push_back(as<std::string>(n[i], k, "a list of strings"));
  }
  void read(const YAML::Node& n, Eigen::Vector3d& f, const std::string& k) const {
    std::vector<double> v;
    read(n, v, k);
    if (v.size() != 3) fail(n, fmt::format("key '{}' must have 3 numbers", k));
    f = {v[0], v[1], v[2]};
  }

  std::string file_;
  std::vector<Level> stack_;
  std::string just_read_;
};

// ---- writer ----
class Writer {
 public:
  template <class T>
  void value(const char* key, T& field, const char* unit, const char* doc) {
    if (flow_) {
      flow_items_.push_back(fmt::format("{}: {}", key, text(field)));
      return;
    }
    line(fmt::format("{}: {}", key, text(field)), comment(unit, doc));
  }
  template <class F>
  void section(const char* key, const char* doc, F fn) {
    line(fmt::format("{}:", key), doc);
    indent_ += 2;
    fn();
    indent_ -= 2;
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char* doc, F fn) {
    if (items.empty()) {
      line(fmt::format("{}: []", key), doc);
      return;
    }
    line(fmt::format("{}:", key), doc);
    for (T& item : items) {
      flow_ = true;
      flow_items_.clear();
      fn(item);
      flow_ = false;
      std::string s = "  - {";
      for (std::size_t i = 0; i < flow_items_.size(); ++i) s += (i ? ", " : "") + flow_items_[i];
      line(s + "}", "");
    }
  }
  bool justRead(const char*) const { return false; }
  std::string out;

 private:
  static std::string comment(const char* unit, const char* doc) {
    std::string u = unit, d = doc;
    return u.empty() ? d : (d.empty() ? u : u + ", " + d);
  }
  void line(const std::string& s, const std::string& c) {
    out += std::string(static_cast<std::size_t>(indent_), ' ') + s;
    if (!c.empty()) out += "  # " + c;
    out += '\n';
  }
  int indent_ = 0;
  bool flow_ = false;
  std::vector<std::string> flow_items_;
};

// ---- docs table ----
class TableWriter {
 public:
  template <class T>
  void value(const char* key, T& field, const char* unit, const char* doc) {
    row(prefix_ + key, text(field), unit, doc);
  }
  template <class F>
  void section(const char* key, const char* doc, F fn) {
    const std::string saved = prefix_;
    if (*doc) row(prefix_ + key, "", "", doc);
    prefix_ += std::string(key) + ".";
    fn();
    prefix_ = saved;
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char* doc, F fn) {
    row(prefix_ + key, items.empty() ? "[]" : fmt::format("{} items", items.size()), "", doc);
    const std::string saved = prefix_;
    prefix_ += std::string(key) + "[].";
    T t{};
    fn(t);
    prefix_ = saved;
  }
  bool justRead(const char*) const { return false; }
  std::string out = "| key | default | unit | meaning |\n| --- | --- | --- | --- |\n";

 private:
  void row(const std::string& k, const std::string& v, const char* unit, const char* doc) {
    out += fmt::format("| `{}` | {} | {} | {} |\n", k, v.empty() ? "" : "`" + v + "`", unit, doc);
  }
  std::string prefix_;
};

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, static_cast<std::size_t>(e.mark.line + 1), "YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(name, 1, "scenario: the file must be a YAML map");
  Scenario s;
  const YAML::Node& croot = root;  // const: lookups must not insert keys
  if (const YAML::Node b = croot["base"]) {
    try {
      s = scenarioByName(b.as<std::string>());
    } catch (const std::exception& e) {
      throw InputError(name, static_cast<std::size_t>(b.Mark().line + 1), std::string("scenario: key 'base': ") + e.what());
    }
  }
  Reader r(root, name);
  r.accept("base");
  visitScenario(r, s);
  r.finish();
  if (const std::string err = s.validate(); !err.empty()) throw InputError(name, 0, "scenario: " + err);
  return s;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

Scenario resolveScenario(const std::string& name_or_path) {
  for (const auto& n : builtinScenarioNames())
    if (n == name_or_path) return scenarioByName(n);
  // Neither a built-in nor a file: most likely a misspelt name.
  const std::filesystem::path p(name_or_path);
  if (!std::filesystem::exists(p) && p.extension() != ".yaml" && p.extension() != ".yml") return scenarioByName(name_or_path);
  return loadScenario(name_or_path);
}

std::string formatScenario(const Scenario& s) {
  Scenario copy = s;  // the visitor takes mutable references; the writer only reads them
  Writer w;
  w.out = "# canyon simulator scenario (docs/simulator.md). Units in the comments.\n";
  visitScenario(w, copy);
  return w.out;
}

void saveScenario(const std::string& path, const Scenario& s) {
  std::ofstream out(path, std::ios::binary);
  out << formatScenario(s);
  if (!out) throw InputError(path, 0, "cannot write the scenario file");
}

std::string scenarioKeyTable() {
  Scenario s;
  TableWriter t;
  visitScenario(t, s);
  return t.out;
}

}  // namespace canyon::sim
