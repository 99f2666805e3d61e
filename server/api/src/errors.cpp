// The JSON error body of every refusal (see errors.h).
#include "sylva/api/errors.h"

#include <nlohmann/json.hpp>

namespace sylva::api {

std::string error_body(const ApiError& e) {
    nlohmann::json j = {{"error", {{"code", e.code}, {"message", e.message}}}};
    j["error"]["field"] = e.field.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.field);
    return j.dump() + "\n";
}

}  // namespace sylva::api
