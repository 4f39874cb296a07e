#pragma once
// A minimal streaming SVG/XML writer: elements are opened and closed explicitly, attribute values
// and text are always escaped, numbers always go through format_px, so every figure is well
// formed and byte-for-byte reproducible. It knows nothing about plots; Figure and BarChart build
// on it.
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bpmcal::reports {

// One attribute: name and its (unescaped) value.
using Attr = std::pair<std::string_view, std::string>;

class SvgWriter {
public:
  // Opens the root <svg> element of width x height px.
  SvgWriter(double width_px, double height_px, std::initializer_list<Attr> root_attributes = {});

  void open(std::string_view name, std::initializer_list<Attr> attributes = {});
  void open(std::string_view name, const std::vector<Attr>& attributes);
  void close();  // the innermost open element
  void leaf(std::string_view name, std::initializer_list<Attr> attributes);
  void leaf(std::string_view name, const std::vector<Attr>& attributes);
  // <name attributes>escaped text</name>
  void text(std::string_view name, std::initializer_list<Attr> attributes, std::string_view content);

  // Closes every open element including <svg> and returns the document (no XML declaration, so
  // that it can be inlined in HTML as is).
  std::string finish();

private:
  void start_tag(std::string_view name, const Attr* first, const Attr* last, bool self_closing);

  std::string out_;
  std::vector<std::string> open_;
  int depth_ = 0;
};

// Builds the d attribute of a <path>: M/L/Z commands with formatted coordinates.
class PathData {
public:
  PathData& move_to(double x, double y);
  PathData& line_to(double x, double y);
  PathData& close();
  bool empty() const { return d_.empty(); }
  const std::string& str() const { return d_; }

private:
  std::string d_;
};

}  // namespace bpmcal::reports
