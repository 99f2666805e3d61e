#pragma once
// The API's error value and its JSON form {"error": {"code", "message", "field"}}.
#include <string>

namespace sylva::api {

struct ApiError {
    int status = 500;
    std::string code;     // stable, machine-readable: "invalid_scene", "queue_full", ...
    std::string message;  // for people: what is wrong and what is allowed
    std::string field;    // JSON pointer of the offending field, or empty
};

std::string error_body(const ApiError& e);

}  // namespace sylva::api
