#pragma once
// A minimal streaming JSON writer (objects, arrays, numbers, strings with escaping). Enough for
// summaries and metric reports; no reading. NaN and infinities are written as null.
#include <string>
#include <vector>

namespace canyon {

class JsonWriter {
 public:
  JsonWriter& beginObject(const std::string& key = {});
  JsonWriter& endObject();
  JsonWriter& beginArray(const std::string& key = {});
  JsonWriter& endArray();
  JsonWriter& value(const std::string& key, double v);
  JsonWriter& value(const std::string& key, long long v);
  JsonWriter& value(const std::string& key, int v) { return value(key, static_cast<long long>(v)); }
  JsonWriter& value(const std::string& key, std::size_t v) { return value(key, static_cast<long long>(v)); }
  JsonWriter& value(const std::string& key, bool v);
  JsonWriter& value(const std::string& key, const std::string& v);
  JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  /// Array elements (inside beginArray).
  JsonWriter& element(double v) { return value({}, v); }
  JsonWriter& element(const std::string& v) { return value({}, v); }

  const std::string& str() const { return out_; }
  static std::string escape(const std::string& s);

 private:
  void prefix(const std::string& key);
  void newline();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
};

}  // namespace canyon
