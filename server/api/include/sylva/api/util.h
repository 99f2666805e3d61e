#pragma once
// Small helpers of the service: base64 and the like.
#include <string>
#include <string_view>

namespace sylva::api {

std::string base64_encode(std::string_view bytes);

// A client's X-Request-ID when it is a safe token (1–64 of A-Z a-z 0-9 . _ -), else a new
// random 16-hex-digit id.
std::string request_id(std::string_view offered);

// Constant-time comparison for secrets (bearer tokens).
bool constant_time_equal(std::string_view a, std::string_view b);

// "Bearer <token>" → token, else empty.
std::string_view bearer_token(std::string_view authorization);

}  // namespace sylva::api
