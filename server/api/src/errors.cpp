// The JSON error body of every refusal (see errors.h).
#include "sylva/api/errors.h"

#include <nlohmann/json.hpp>

#include "sylva/scene/scene.h"

namespace sylva::api {

std::string error_body(const ApiError& e) {
    nlohmann::json j = {{"error", {{"code", e.code}, {"message", e.message}}}};
    j["error"]["field"] = e.field.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.field);
    // Messages and fields may quote what a client sent: bytes that are not UTF-8 are
    // written as U+FFFD rather than thrown (type_error 316) as a second, internal error.
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

ApiError request_error(const scene::SceneError& e, const char* invalid_code) {
    const auto& i = e.issues().front();
    if (e.malformed()) return {400, "malformed_json", i.message, i.field};
    return {422, invalid_code, i.message, i.field};
}

}  // namespace sylva::api
