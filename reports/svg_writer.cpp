#include "reports/svg_writer.hpp"

#include <cassert>

#include "reports/number_format.hpp"
#include "reports/xml_text.hpp"

namespace bpmcal::reports {

SvgWriter::SvgWriter(double width_px, double height_px, std::initializer_list<Attr> root_attributes) {
  std::vector<Attr> attrs = {{"xmlns", "http://www.w3.org/2000/svg"},
                             {"width", format_px(width_px)},
                             {"height", format_px(height_px)},
                             {"viewBox", "0 0 " + format_px(width_px) + " " + format_px(height_px)}};
  attrs.insert(attrs.end(), root_attributes.begin(), root_attributes.end());
  open("svg", attrs);
}

void SvgWriter::start_tag(std::string_view name, const Attr* first, const Attr* last,
                          bool self_closing) {
  out_.append(static_cast<std::size_t>(depth_), ' ');
  out_ += '<';
  out_ += name;
  for (const Attr* a = first; a != last; ++a) {
    out_ += ' ';
    out_ += a->first;
    out_ += "=\"";
    out_ += xml_escape(a->second);
    out_ += '"';
  }
  out_ += self_closing ? "/>" : ">";
}

void SvgWriter::open(std::string_view name, std::initializer_list<Attr> attributes) {
  start_tag(name, attributes.begin(), attributes.end(), false);
  out_ += '\n';
  open_.emplace_back(name);
  ++depth_;
}

void SvgWriter::open(std::string_view name, const std::vector<Attr>& attributes) {
  start_tag(name, attributes.data(), attributes.data() + attributes.size(), false);
  out_ += '\n';
  open_.emplace_back(name);
  ++depth_;
}

void SvgWriter::close() {
  assert(!open_.empty());
  --depth_;
  out_.append(static_cast<std::size_t>(depth_), ' ');
  out_ += "</" + open_.back() + ">\n";
  open_.pop_back();
}

void SvgWriter::leaf(std::string_view name, std::initializer_list<Attr> attributes) {
  start_tag(name, attributes.begin(), attributes.end(), true);
  out_ += '\n';
}

void SvgWriter::leaf(std::string_view name, const std::vector<Attr>& attributes) {
  start_tag(name, attributes.data(), attributes.data() + attributes.size(), true);
  out_ += '\n';
}

void SvgWriter::text(std::string_view name, std::initializer_list<Attr> attributes,
                     std::string_view content) {
  start_tag(name, attributes.begin(), attributes.end(), false);
  out_ += xml_escape(content);
  out_ += "</";
  out_ += name;
  out_ += ">\n";
}

std::string SvgWriter::finish() {
  while (!open_.empty()) close();
  return std::move(out_);
}

PathData& PathData::move_to(double x, double y) {
  if (!d_.empty()) d_ += ' ';
  d_ += 'M' + format_px(x) + ',' + format_px(y);
  return *this;
}

PathData& PathData::line_to(double x, double y) {
  d_ += 'L' + format_px(x) + ',' + format_px(y);
  return *this;
}

PathData& PathData::close() {
  d_ += 'Z';
  return *this;
}

}  // namespace bpmcal::reports
