#pragma once
// Escaping of text for XML/HTML content and attribute values. Every string that reaches an SVG
// or HTML document from outside (titles, axis labels, data-set names, notes from a CSV) goes
// through xml_escape, so that a '<' or '&' in a rock description cannot break the document.
#include <string>
#include <string_view>

namespace bpmcal::reports {

// Replaces & < > " ' by their entity references. Control characters other than tab, newline and
// carriage return (not allowed in XML 1.0) become U+FFFD, so the output is always well formed.
std::string xml_escape(std::string_view text);

}  // namespace bpmcal::reports
