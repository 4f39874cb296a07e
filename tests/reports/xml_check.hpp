#pragma once
// A tiny well-formedness checker for the SVG and HTML the reports write: every tag closed in
// order, attribute values quoted, every '&' starting a known entity, no stray '<' in text. Not a
// full XML parser — just strict enough to catch what a writer bug would produce. In HTML mode the
// void elements (meta, br, ...) need no end tag and <style> content is raw text.
#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bpmcal::reports::test {

struct XmlCheck {
  std::optional<std::string> error;      // the first problem found, with its byte offset
  std::map<std::string, int> elements;   // element name -> count
  std::vector<std::string> texts;        // text content of every element (unescaped not applied)
};

inline bool valid_entity(std::string_view s, std::size_t amp) {
  for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&#39;", "&apos;"}) {
    if (s.substr(amp, std::string_view(e).size()) == e) return true;
  }
  if (s.substr(amp, 2) == "&#") {
    std::size_t k = amp + 2;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k;
    return k > amp + 2 && k < s.size() && s[k] == ';';
  }
  return false;
}

inline XmlCheck check_xml(std::string_view s, bool html = false) {
  XmlCheck r;
  std::vector<std::string> stack;
  auto fail = [&](std::size_t at, const std::string& what) {
    if (!r.error) r.error = "at byte " + std::to_string(at) + ": " + what;
  };
  const std::vector<std::string> void_elements = {"meta", "br", "hr", "img", "link", "input"};
  std::size_t i = 0;
  bool seen_root = false;
  while (i < s.size() && !r.error) {
    if (s[i] != '<') {
      const std::size_t next = s.find('<', i);
      const std::string_view text = s.substr(i, next == std::string_view::npos ? s.size() - i : next - i);
      for (std::size_t k = 0; k < text.size(); ++k) {
        if (text[k] == '&' && !valid_entity(text, k)) fail(i + k, "bare '&' in text");
        if (text[k] == '>') fail(i + k, "unescaped '>' in text");
      }
      bool blank = true;
      for (char c : text) blank = blank && std::isspace(static_cast<unsigned char>(c));
      if (!blank && stack.empty()) fail(i, "text outside the root element");
      if (!blank) r.texts.emplace_back(text);
      i += text.size();
      continue;
    }
    if (s.substr(i, 4) == "<!--") {
      const std::size_t end = s.find("-->", i);
      if (end == std::string_view::npos) { fail(i, "unterminated comment"); break; }
      i = end + 3;
      continue;
    }
    if (s.substr(i, 2) == "<!") {
      if (!html || stack.size() > 0) fail(i, "declaration where not allowed");
      const std::size_t end = s.find('>', i);
      if (end == std::string_view::npos) { fail(i, "unterminated declaration"); break; }
      i = end + 1;
      continue;
    }
    const bool closing = s.substr(i, 2) == "</";
    std::size_t k = i + (closing ? 2 : 1);
    const std::size_t name_start = k;
    while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '-' || s[k] == ':')) ++k;
    const std::string name(s.substr(name_start, k - name_start));
    if (name.empty()) { fail(i, "'<' not starting a tag"); break; }
    if (closing) {
      if (k >= s.size() || s[k] != '>') { fail(k, "malformed end tag </" + name); break; }
      if (stack.empty() || stack.back() != name) {
        fail(i, "end tag </" + name + "> does not match <" + (stack.empty() ? "" : stack.back()) + ">");
        break;
      }
      stack.pop_back();
      i = k + 1;
      continue;
    }
    // Attributes: name="value", separated by spaces.
    bool self_closing = false;
    while (k < s.size() && !r.error) {
      while (k < s.size() && s[k] == ' ') ++k;
      if (s[k] == '>') { ++k; break; }
      if (s.substr(k, 2) == "/>") { self_closing = true; k += 2; break; }
      const std::size_t an = k;
      while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '-' || s[k] == ':')) ++k;
      if (k == an || s.substr(k, 2) != "=\"") { fail(k, "malformed attribute in <" + name + ">"); break; }
      k += 2;
      const std::size_t vend = s.find('"', k);
      if (vend == std::string_view::npos) { fail(k, "unterminated attribute value"); break; }
      const std::string_view value = s.substr(k, vend - k);
      for (std::size_t q = 0; q < value.size(); ++q) {
        if (value[q] == '<') fail(k + q, "'<' in attribute value");
        if (value[q] == '&' && !valid_entity(value, q)) fail(k + q, "bare '&' in attribute value");
      }
      k = vend + 1;
    }
    if (r.error) break;
    if (stack.empty() && seen_root) { fail(i, "second root element <" + name + ">"); break; }
    seen_root = true;
    ++r.elements[name];
    i = k;
    const bool is_void = html && std::find(void_elements.begin(), void_elements.end(), name) != void_elements.end();
    if (self_closing || is_void) continue;
    if (html && name == "style") {
      const std::size_t end = s.find("</style>", i);
      if (end == std::string_view::npos) { fail(i, "unterminated <style>"); break; }
      i = end + 8;
      continue;
    }
    stack.push_back(name);
  }
  if (!r.error && !stack.empty()) r.error = "unclosed element <" + stack.back() + ">";
  if (!r.error && !seen_root) r.error = "no root element";
  return r;
}

// Attributes of every start tag <name ...> in document order (values as written, not unescaped).
inline std::vector<std::map<std::string, std::string>> elements_named(std::string_view s,
                                                                      const std::string& name) {
  std::vector<std::map<std::string, std::string>> out;
  const std::string open = "<" + name + " ";
  for (std::size_t at = s.find(open); at != std::string_view::npos; at = s.find(open, at + 1)) {
    const std::size_t end = s.find('>', at);
    std::map<std::string, std::string> attrs;
    std::size_t k = at + open.size();
    while (k < end) {
      const std::size_t eq = s.find("=\"", k);
      if (eq == std::string_view::npos || eq > end) break;
      const std::size_t vend = s.find('"', eq + 2);
      std::string key(s.substr(k, eq - k));
      while (!key.empty() && key.front() == ' ') key.erase(key.begin());
      attrs[key] = std::string(s.substr(eq + 2, vend - eq - 2));
      k = vend + 1;
    }
    out.push_back(std::move(attrs));
  }
  return out;
}

// The attribute's value, or "" when the element has none.
inline std::string attr(const std::map<std::string, std::string>& element, const std::string& key) {
  const auto it = element.find(key);
  return it == element.end() ? std::string() : it->second;
}

}  // namespace bpmcal::reports::test
