#pragma once
// A small streaming JSON writer: keys appear in the order written (stable output for the
// calibration layer and the reports), numbers in the shortest form that reads back to the same
// double (std::to_chars), non-finite numbers as null, strings escaped per RFC 8259.
#include <string>
#include <string_view>
#include <vector>

namespace bpmcal::doe {

class JsonWriter {
public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  // inline_items: all items on one line (for short arrays of numbers)
  JsonWriter& begin_array(bool inline_items = false);
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(double v);
  JsonWriter& value(int v);
  JsonWriter& value(long long v);
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();
  template <class T>
  JsonWriter& field(std::string_view k, const T& v) { key(k); return value(v); }

  const std::string& str() const { return out_; }

  static std::string number(double v);
  static std::string quote(std::string_view s);

private:
  struct Level { bool array; bool inline_items; bool empty; };
  void before_value();
  void newline();
  std::string out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace bpmcal::doe
