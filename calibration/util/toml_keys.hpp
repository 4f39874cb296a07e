#pragma once
// Unknown keys in an input file are errors (a typo must not pass silently). Shared by every TOML
// reader (scenes, SPB parameter files, ...), so they all name the first unknown key the same way.
#include <initializer_list>
#include <string>
#include <toml++/toml.h>

#include "calibration/util/input_error.hpp"

namespace bpmcal::io {

// Throws InputError "FILE:LINE: WHEREkey: unknown key (expected one of: a, b, ...)" for the first
// key of `t` not in `allowed`. `where` is the dotted prefix of the table ("" for the root).
inline void reject_unknown_keys(const std::string& file, const toml::table& t,
                                const std::string& where,
                                std::initializer_list<const char*> allowed) {
  for (auto&& [k, v] : t) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || k.str() == a;
    if (ok) continue;
    std::string list;
    for (const char* a : allowed) {
      if (!list.empty()) list += ", ";
      list += a;
    }
    throw InputError(file, static_cast<long>(k.source().begin.line), where + std::string(k.str()),
                     "unknown key (expected one of: " + list + ")");
  }
}

}  // namespace bpmcal::io
