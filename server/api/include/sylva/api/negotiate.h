#pragma once
// Which representation a render answers with: an explicit output.format wins; else the
// Accept header chooses among image/png, image/x-exr and application/json (q-values,
// wildcards); nothing acceptable → 406.
#include <optional>
#include <string>
#include <string_view>

#include "sylva/scene/scene.h"

namespace sylva::api {

enum class Representation { Png, Exr, Json };

const char* content_type(Representation r);

// nullopt: nothing the client accepts can be produced (406).
std::optional<Representation> negotiate(scene::OutputFormat explicit_format, std::string_view accept);

}  // namespace sylva::api
