#pragma once
// Scenario files. Every key is optional (missing keys keep their defaults, those of the built-in
// `urban-canyon`); a top-level `base: NAME` starts from another built-in scenario instead.
// Unknown keys, wrong types and invalid values (Scenario::validate) throw InputError naming the
// file, line and key. The key list is in scenario_fields.h; docs/simulator.md has the table.
#include <string>

#include "sim/scenario.h"

namespace canyon::sim {

/// Parses YAML text; `name` is the file name used in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& name);
/// Reads a scenario file (InputError when it cannot be read).
Scenario loadScenario(const std::string& path);
/// A built-in scenario name, or else a YAML file path. UsageError for a name that is neither a
/// built-in nor an existing file (unless it ends in .yaml / .yml: InputError, cannot open).
Scenario resolveScenario(const std::string& name_or_path);

/// Every key with its value and a unit comment; parseScenario(formatScenario(s)) == s, and the
/// text depends only on s (shortest round-trip number formatting).
std::string formatScenario(const Scenario& s);
void saveScenario(const std::string& path, const Scenario& s);

/// Markdown table of every key: key, default, unit, meaning.
std::string scenarioKeyTable();

}  // namespace canyon::sim
