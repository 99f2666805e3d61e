#pragma once
// Which representation a render answers with (Representation): an explicit output.format,
// else what the Accept header chooses (negotiate); nothing acceptable → 406.
#include <optional>
#include <string>
#include <string_view>

#include "sylva/scene/scene.h"

namespace sylva::api {

// A format of the table, or the JSON envelope (which carries a PNG, or the GIF of an
// animation).
struct Representation {
    scene::OutputFormat format = scene::OutputFormat::Png;
    bool envelope = false;
    bool operator==(const Representation&) const = default;
    std::string_view media_type() const;
};

// An explicit output.format wins; else the Accept header chooses among the output formats'
// media types (scene::kOutputFormats) and application/json (q-values, wildcards; PNG first
// when the client is indifferent).
// nullopt: nothing the client accepts can be produced (406). An animation can only be a GIF,
// JSON (with the GIF inside) or the tar bundle; a LiDAR scan (`scan`) LAS, PLY or its tar.
std::optional<Representation> negotiate(scene::OutputFormat explicit_format, std::string_view accept, bool animated = false,
                                        bool scan = false);
// The media types negotiate() chooses among, for a 406's message.
std::string acceptable_types(bool animated, bool scan = false);

}  // namespace sylva::api
