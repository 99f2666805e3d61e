#pragma once
// The scene reference, generated from the schema file (docs/scene.md is its output).
#include <string>

#include "sylva/scene/json_schema.h"

namespace sylva::scene {

// Markdown: one table row per field (JSON pointer, type, allowed values, default,
// description), in schema order.
std::string schema_markdown(const JsonSchema& schema);

}  // namespace sylva::scene
