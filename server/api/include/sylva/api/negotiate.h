#pragma once
// Which representation a render answers with: an explicit output.format wins; else the
// Accept header chooses among image/png, image/jpeg, image/webp, image/x-exr and
// application/json (q-values, wildcards; PNG first when the client is indifferent), and
// image/gif; nothing acceptable → 406.
#include <optional>
#include <string>
#include <string_view>

#include "sylva/scene/scene.h"

namespace sylva::api {

enum class Representation { Png, Jpeg, Webp, Exr, Gif, Json, Tar };  // Tar: the ground-truth bundle (application/x-tar)

const char* content_type(Representation r);

// nullopt: nothing the client accepts can be produced (406). An animation (frames > 1) can
// only be a GIF, JSON (with the GIF inside) or the tar bundle.
std::optional<Representation> negotiate(scene::OutputFormat explicit_format, std::string_view accept, bool animated = false);

}  // namespace sylva::api
