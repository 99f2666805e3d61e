#pragma once
// The API's error value and its JSON form {"error": {"code", "message", "field"}}.
#include <string>

namespace sylva::scene {
class SceneError;
}

namespace sylva::api {

struct ApiError {
    int status = 500;
    std::string code;     // stable, machine-readable: "invalid_scene", "queue_full", ...
    std::string message;  // for people: what is wrong and what is allowed
    std::string field;    // JSON pointer of the offending field, or empty
};

// Always valid JSON: a byte of message or field that is not UTF-8 is written as U+FFFD.
std::string error_body(const ApiError& e);

// A refused request body as the routes answer it: 400 malformed_json when the text is not
// JSON (SceneError::malformed: not UTF-8, a syntax error, too deep, a key given twice),
// else 422 `invalid_code`; the first issue's message and field.
ApiError request_error(const scene::SceneError& e, const char* invalid_code = "invalid_scene");

}  // namespace sylva::api
