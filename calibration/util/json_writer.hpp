#pragma once
// A small streaming JSON writer (no JSON library is installed). Output is deterministic: keys
// in the order written, numbers as shortest-round-trip-at-15-digits text (number_text.hpp),
// NaN and infinities as null. Two-space indentation, one member per line.
#include <string>
#include <vector>

namespace bpmcal::calib {

class JsonWriter {
public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(int v);
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null();
  template <class T>
  JsonWriter& member(const std::string& k, const T& v) {
    key(k);
    return value(v);
  }
  // Throws std::logic_error when objects/arrays are left open.
  std::string str() const;

  static std::string quote(const std::string& s);

private:
  void before_value();
  struct Level {
    bool object;
    int count;
  };
  std::string out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace bpmcal::calib
