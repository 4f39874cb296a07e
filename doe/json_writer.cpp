#include "doe/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace bpmcal::doe {

std::string JsonWriter::number(double v) {
  if (!std::isfinite(v)) return "null";
  if (v == 0.0) return "0";  // also for -0
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string JsonWriter::quote(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  o += '"';
  return o;
}

void JsonWriter::newline() {
  out_ += '\n';
  out_.append(2 * stack_.size(), ' ');
}

void JsonWriter::before_value() {
  if (after_key_) { after_key_ = false; return; }
  if (stack_.empty()) return;
  Level& l = stack_.back();
  if (!l.empty) out_ += l.inline_items ? ", " : ",";
  if (!l.inline_items) newline();
  l.empty = false;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  stack_.push_back({false, false, true});
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline();
  out_ += '}';
  if (stack_.empty()) out_ += '\n';
  return *this;
}

JsonWriter& JsonWriter::begin_array(bool inline_items) {
  before_value();
  out_ += '[';
  stack_.push_back({true, inline_items, true});
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  const Level l = stack_.back();
  stack_.pop_back();
  if (!l.empty && !l.inline_items) newline();
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  before_value();
  out_ += quote(k);
  out_ += ": ";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) { before_value(); out_ += number(v); return *this; }
JsonWriter& JsonWriter::value(int v) { before_value(); out_ += std::to_string(v); return *this; }
JsonWriter& JsonWriter::value(long long v) { before_value(); out_ += std::to_string(v); return *this; }
JsonWriter& JsonWriter::value(bool v) { before_value(); out_ += v ? "true" : "false"; return *this; }
JsonWriter& JsonWriter::value(std::string_view v) { before_value(); out_ += quote(v); return *this; }
JsonWriter& JsonWriter::null() { before_value(); out_ += "null"; return *this; }

}  // namespace bpmcal::doe
