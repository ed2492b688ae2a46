#pragma once
// A table of configuration keys bound to fields of typed option structs. Every key has a unit and
// a description, so the effective configuration can be printed completely (--print-config) and
// unknown keys are refused by name. Values are set from strings ("--set KEY=VALUE", YAML scalars).
#include <functional>
#include <string>
#include <vector>

namespace canyon::config {

struct Entry {
  std::string key;          ///< dotted, e.g. "spp.elevation_mask_deg"
  std::string unit;         ///< "deg", "m", "" ...
  std::string description;
  std::function<void(const std::string&)> set;  ///< throws UsageError on a bad value
  std::function<std::string()> get;
};

class Registry {
 public:
  void add(const std::string& key, double& field, std::string unit, std::string description);
  void add(const std::string& key, int& field, std::string unit, std::string description);
  void add(const std::string& key, bool& field, std::string description);
  void add(const std::string& key, std::string& field, std::string description,
           std::vector<std::string> allowed = {});
  void add(const std::string& key, std::vector<std::string>& field, std::string description);
  void addCustom(Entry e);

  /// Throws UsageError naming the key if it is unknown or the value does not parse.
  void set(const std::string& key, const std::string& value);
  /// "KEY=VALUE"
  void setAssignment(const std::string& assignment);
  bool has(const std::string& key) const;
  std::string get(const std::string& key) const;
  const std::vector<Entry>& entries() const { return entries_; }

  /// Applies a YAML file: nested maps become dotted keys; sequences set list keys.
  void applyYamlFile(const std::string& path);
  void applyYamlString(const std::string& text, const std::string& name);

  /// "key: value  # [unit] description" lines, grouped by top-level section; valid YAML.
  std::string dump() const;

 private:
  Entry* find(const std::string& key);
  const Entry* find(const std::string& key) const;
  std::vector<Entry> entries_;
};

}  // namespace canyon::config
