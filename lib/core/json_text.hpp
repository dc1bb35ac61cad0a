// The one JSON reader of the project's input files (configuration, event, probe
// configuration, encounter diagnostics): strict where nlohmann::json is lenient.
//  - a duplicate key in an object is an error (nlohmann keeps the last one silently);
//  - a number that does not fit a double (1e400) or an integer literal that overflows
//    is an error naming the key (nlohmann throws out_of_range, which would otherwise
//    reach the tools as an internal error);
//  - syntax errors name the file and the position.
// Every failure throws Error(kind) "source: ..." (kind: Input for data files, Config
// for the run configuration).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"

namespace shearagg {

nlohmann::json parse_json_text(const std::string& text, const std::string& source, ErrorKind kind);

// Checked conversion of a JSON number to an int64: Error(kind) "source: key 'key': ..."
// unless it is an integral value representable as int64 (no undefined behaviour for
// 1e30 or NaN).
std::int64_t json_to_int64(const nlohmann::json& v, const std::string& source, const std::string& key, ErrorKind kind);

}  // namespace shearagg
