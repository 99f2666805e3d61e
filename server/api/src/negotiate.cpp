// Content negotiation: the representation a request gets (see negotiate.h).
#include "sylva/api/negotiate.h"

#include <cstdlib>
#include <span>
#include <vector>

namespace sylva::api {

std::string_view Representation::media_type() const {
    return envelope ? std::string_view("application/json") : scene::output_format_info(format).media_type;
}

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

struct Range {
    std::string type;  // lower case, e.g. "image/png", "image/*", "*/*"
    double q = 1.0;
};

std::vector<Range> parse_accept(std::string_view accept) {
    std::vector<Range> out;
    while (!accept.empty()) {
        const auto comma = accept.find(',');
        std::string_view item = trim(accept.substr(0, comma));
        accept = comma == std::string_view::npos ? std::string_view() : accept.substr(comma + 1);
        if (item.empty()) continue;
        Range r;
        const auto semi = item.find(';');
        std::string_view type = trim(item.substr(0, semi));
        for (char c : type) r.type += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
        std::string_view params = semi == std::string_view::npos ? std::string_view() : item.substr(semi + 1);
        while (!params.empty()) {
            const auto s2 = params.find(';');
            std::string_view p = trim(params.substr(0, s2));
            params = s2 == std::string_view::npos ? std::string_view() : params.substr(s2 + 1);
            if (p.size() > 2 && (p[0] == 'q' || p[0] == 'Q') && p[1] == '=') r.q = std::strtod(std::string(p.substr(2)).c_str(), nullptr);
        }
        out.push_back(r);
    }
    return out;
}

// The q the client gives `type` (the most specific matching range wins).
double quality(const std::vector<Range>& ranges, std::string_view type) {
    int best_specificity = -1;
    double q = 0.0;
    const std::string_view major = type.substr(0, type.find('/'));
    for (const auto& r : ranges) {
        int spec = -1;
        if (r.type == type) spec = 2;
        else if (r.type.size() == major.size() + 2 && r.type.compare(0, major.size(), major) == 0 && r.type.ends_with("/*")) spec = 1;
        else if (r.type == "*/*") spec = 0;
        if (spec > best_specificity) {
            best_specificity = spec;
            q = r.q;
        }
    }
    return q;
}

// In order of preference when the client is indifferent: the table's still formats, JSON,
// then the animated ones; an animation only those that hold every view, JSON after the first;
// a LiDAR scan its own formats (las first).
std::vector<Representation> candidates(bool animated, bool scan) {
    std::vector<Representation> out;
    if (scan) {
        for (const auto& f : scene::kOutputFormats)
            if (f.scan && !f.picture) out.push_back({f.value, false});
        for (const auto& f : scene::kOutputFormats)
            if (f.scan && f.picture) out.push_back({f.value, false});
        return out;
    }
    for (const auto& f : scene::kOutputFormats)
        if (!f.every_view && !animated && f.picture) out.push_back({f.value, false});
    if (!animated) out.push_back({scene::OutputFormat::Png, true});
    for (const auto& f : scene::kOutputFormats)
        if (f.every_view && f.picture) {
            out.push_back({f.value, false});
            if (animated && out.size() == 1) out.push_back({f.value, true});
        }
    for (const auto& f : scene::kOutputFormats)  // the forest itself, only when asked for
        if (f.model) out.push_back({f.value, false});
    return out;
}

}  // namespace

std::string acceptable_types(bool animated, bool scan) {
    std::string out;
    for (const auto& r : candidates(animated, scan)) out += (out.empty() ? "" : ", ") + std::string(r.media_type());
    return out;
}

std::optional<Representation> negotiate(scene::OutputFormat explicit_format, std::string_view accept, bool animated, bool scan) {
    if (explicit_format != scene::OutputFormat::Unset) return Representation{explicit_format, false};
    const std::vector<Representation> order = candidates(animated, scan);
    if (trim(accept).empty()) return order.front();
    const auto ranges = parse_accept(accept);
    std::optional<Representation> best;
    double best_q = 0.0;
    for (const auto& r : order) {
        const double q = quality(ranges, r.media_type());
        if (q > best_q) {
            best_q = q;
            best = r;
        }
    }
    return best;
}

}  // namespace sylva::api
