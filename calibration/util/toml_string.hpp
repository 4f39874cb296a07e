#pragma once
// Strings for the TOML files we write by hand (dataset manifests, material records, SPB
// configurations). A TOML basic string takes exactly JSON's escapes (TOML 1.0, "Basic strings")
// and also forbids a raw DEL, so nlohmann-json's string quoting serves both formats.
#include <string>

namespace bpmcal::calib {

// "..." with ", \, control characters and DEL escaped; invalid UTF-8 becomes U+FFFD (TOML files
// must be valid UTF-8).
std::string toml_basic_string(const std::string& s);

}  // namespace bpmcal::calib
