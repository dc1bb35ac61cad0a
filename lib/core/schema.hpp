// A small validator for the subset of JSON Schema (draft 7) that the run
// configuration uses: type (single or list), properties, additionalProperties:false,
// required, enum, minimum/maximum, exclusiveMinimum/exclusiveMaximum and default.
// The schema file (workflow/schemas/config.schema.json) is the single source of
// truth for keys, types, ranges, defaults and units; the tools embed it, the
// Snakemake workflow validates against the same file.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace shearagg {

// Validates `doc` against `schema` and fills in defaults (in place). Throws
// Error(Config) with "<source>: key 'a.b.c': <problem>" at the first violation.
void validate_and_fill(nlohmann::json& doc, const nlohmann::json& schema, const std::string& source);

}  // namespace shearagg
