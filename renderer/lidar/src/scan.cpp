// Pulse patterns, the beam's sub-rays and the merging of their hits into returns (see scan.h).
#include "sylva/lidar/scan.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

namespace sylva::lidar {

namespace {
constexpr double kTurnSeconds = 20.0;  // between flight lines (gps_time only)
constexpr float kSideOverlap = 0.3f;   // the default line spacing's

// splitmix64: the range noise of pulse i, return k, from the seed alone.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
float gaussian(std::uint64_t key) {
    const std::uint64_t a = mix(key), b = mix(a);
    const double u1 = (double(a >> 11) + 0.5) * 0x1.0p-53, u2 = double(b >> 11) * 0x1.0p-53;
    return float(std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2));
}
}  // namespace

PulsePattern::PulsePattern(const scene::SceneSpec::Lidar& spec, const model::Terrain& terrain, glm::vec2 area_min, glm::vec2 area_max)
    : spec_(spec), flight_(spec.scanner != scene::Scanner::Terrestrial) {
    if (flight_) {
        if (spec.area_width_m > 0.0f) {
            area_min = {-0.5f * spec.area_width_m, -0.5f * spec.area_depth_m};
            area_max = -area_min;
        }
        centre_ = 0.5f * (area_min + area_max);
        const float h = glm::radians(spec.heading_deg);
        along_ = {std::sin(h), 0.0f, -std::cos(h)};
        across_ = {std::cos(h), 0.0f, std::sin(h)};
        float amin = 1e30f, amax = -1e30f, cmin = 1e30f, cmax = -1e30f;
        for (const glm::vec2 c : {area_min, area_max, glm::vec2(area_min.x, area_max.y), glm::vec2(area_max.x, area_min.y)}) {
            const glm::vec2 d = c - centre_;
            const float a = d.x * along_.x + d.y * along_.z, x = d.x * across_.x + d.y * across_.z;
            amin = std::min(amin, a), amax = std::max(amax, a), cmin = std::min(cmin, x), cmax = std::max(cmax, x);
        }
        along_min_ = amin, along_max_ = amax;
        const glm::vec2 ground = terrain.range(area_min, area_max);
        fly_y_ = ground.y + spec.altitude_m;
        swath_ = 2.0f * spec.altitude_m * std::tan(glm::radians(spec.scan_angle_deg));
        const float spacing = spec.line_spacing_m > 0.0f ? spec.line_spacing_m : swath_ * (1.0f - kSideOverlap);
        const float span = cmax - cmin;
        const auto n = std::max<std::uint32_t>(1, std::uint32_t(std::ceil(span / std::max(spacing, 1e-3f) - 1e-4f)));
        scan_rate_ =
            spec.scan_rate_hz > 0.0f ? spec.scan_rate_hz : std::sqrt(spec.pulse_rate_hz * spec.speed_mps / std::max(swath_, 1e-3f));
        const double seconds = double(amax - amin) / spec.speed_mps;
        const auto per_line = std::max<std::uint64_t>(1, std::uint64_t(seconds * spec.pulse_rate_hz));
        double t = 0.0;
        for (std::uint32_t j = 0; j < n; ++j) {
            line_first_.push_back(total_);
            line_offset_.push_back(0.5f * (cmin + cmax) + (float(j) - 0.5f * float(n - 1)) * spacing);
            line_start_time_.push_back(t);
            total_ += per_line;
            t += seconds + kTurnSeconds;
        }
    } else {
        for (const glm::vec3& p : spec.positions) stations_.push_back({p.x, terrain.height(p.x, p.z) + p.y, p.z});
        columns_ = std::max<std::uint64_t>(1, std::uint64_t(std::llround(360.0 / spec.horizontal_step_deg)));
        rows_ = std::uint64_t(std::floor((spec.max_elevation_deg - spec.min_elevation_deg) / spec.vertical_step_deg + 1e-4)) + 1;
        total_ = columns_ * rows_ * stations_.size();
    }
    if (total_ > kMaxPulses)
        throw scene::SceneError(flight_ ? "/lidar/pulse_rate_hz" : "/lidar/horizontal_step_deg",
                                "the scan would cast " + std::to_string(total_) + " pulses, more than the " + std::to_string(kMaxPulses) +
                                    " one scan may; lower the pulse rate, " +
                                    (flight_ ? std::string("raise the speed or cover a smaller area") : std::string("coarsen the steps")));
}

Pulse PulsePattern::operator()(std::uint64_t i) const {
    Pulse p;
    if (flight_) {
        const auto line = std::size_t(std::upper_bound(line_first_.begin(), line_first_.end(), i) - line_first_.begin()) - 1;
        const std::uint64_t k = i - line_first_[line];
        const double t = double(k) / spec_.pulse_rate_hz;
        // Serpentine: odd lines fly back.
        const bool back = (line & 1u) != 0;
        const float along = back ? along_max_ - float(t * spec_.speed_mps) : along_min_ + float(t * spec_.speed_mps);
        const glm::vec3 dir_along = back ? -along_ : along_;
        const glm::vec3 right(dir_along.z * -1.0f, 0.0f, dir_along.x);  // to the right of the flight: forward × up
        const glm::vec2 c = centre_ + glm::vec2(along_.x, along_.z) * along + glm::vec2(across_.x, across_.z) * line_offset_[line];
        p.origin = {c.x, fly_y_, c.y};
        // The mirror: a triangle wave across ±scan_angle, scan_rate sweeps a second.
        const double sweeps = t * scan_rate_;
        const auto sweep = std::uint64_t(sweeps);
        const double phase = sweeps - double(sweep);
        const bool rightward = (sweep & 1u) == 0;
        const float a = spec_.scan_angle_deg * float(rightward ? 2.0 * phase - 1.0 : 1.0 - 2.0 * phase);
        const float ar = glm::radians(a);
        p.direction = glm::normalize(std::sin(ar) * right + glm::vec3(0.0f, -std::cos(ar), 0.0f));
        p.scan_angle_deg = a;
        p.scan_direction = rightward;
        p.edge = std::uint64_t(double(k + 1) / spec_.pulse_rate_hz * scan_rate_) != sweep;
        p.gps_time = line_start_time_[line] + t;
        p.source = static_cast<std::uint16_t>(line + 1);
    } else {
        const std::uint64_t per_station = columns_ * rows_;
        const std::uint64_t station = i / per_station, k = i % per_station;
        const std::uint64_t col = k / rows_, row = k % rows_;
        const double az = glm::radians(double(col) * spec_.horizontal_step_deg);
        const double el = glm::radians(spec_.min_elevation_deg + double(row) * spec_.vertical_step_deg);
        p.origin = stations_[station];
        p.direction =
            glm::normalize(glm::vec3(float(std::cos(el) * std::sin(az)), float(std::sin(el)), float(-std::cos(el) * std::cos(az))));
        p.scan_angle_deg = float(glm::degrees(el));
        p.gps_time = double(i) / spec_.pulse_rate_hz;
        p.source = static_cast<std::uint16_t>(station + 1);
    }
    return p;
}

Scan scan(const ScanGeometry& geometry, const model::Terrain& terrain, const PulsePattern& pattern, const scene::SceneSpec::Lidar& spec) {
    Scan out;
    const auto t0 = std::chrono::steady_clock::now();
    // The beam: a Gaussian of 1/e² radius w = divergence / 2, sampled at its centre and a ring
    // of six at 0.6 w, each weighted by the profile there.
    const float w = 0.5e-3f * spec.divergence_mrad;
    const std::uint32_t subs = w > 0.0f ? kSubRays : 1;
    std::array<glm::vec2, kSubRays> offset{};
    std::array<float, kSubRays> weight{};
    float weight_sum = 0.0f;
    for (std::uint32_t s = 0; s < subs; ++s) {
        const float r = s == 0 ? 0.0f : 0.6f * w, phi = float(s) * 1.0471976f;
        offset[s] = {r * std::cos(phi), r * std::sin(phi)};
        weight[s] = w > 0.0f ? std::exp(-2.0f * (r * r) / (w * w)) : 1.0f;
        weight_sum += weight[s];
    }
    for (std::uint32_t s = 0; s < subs; ++s) weight[s] /= weight_sum;

    const std::uint64_t n = pattern.size();
    constexpr std::uint64_t kBlock = 4096;
    const auto blocks = static_cast<std::int64_t>((n + kBlock - 1) / kBlock);
    std::vector<std::vector<ScanPoint>> parts(static_cast<std::size_t>(blocks));
    std::vector<std::uint64_t> ground_pulses(static_cast<std::size_t>(blocks), 0);
    std::vector<double> ground_energy(static_cast<std::size_t>(blocks), 0.0);
    const float max_returns = float(std::max<std::uint32_t>(1, spec.max_returns));
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < blocks; ++b) {
        auto& pts = parts[std::size_t(b)];
        struct Hit {
            Surface s;
            float energy;  // weight · reflectance · cos(incidence)
            float weight;
        };
        std::array<Hit, kSubRays> hits;
        const std::uint64_t end = std::min(n, std::uint64_t(b + 1) * kBlock);
        for (std::uint64_t i = std::uint64_t(b) * kBlock; i < end; ++i) {
            const Pulse p = pattern(i);
            const glm::vec3 d = p.direction;
            const glm::vec3 u =
                glm::normalize(std::abs(d.y) < 0.9f ? glm::cross(d, glm::vec3(0, 1, 0)) : glm::cross(d, glm::vec3(1, 0, 0)));
            const glm::vec3 v = glm::cross(d, u);
            std::uint32_t count = 0;
            float ground = 0.0f;
            for (std::uint32_t s = 0; s < subs; ++s) {
                const glm::vec3 dir = glm::normalize(d + offset[s].x * u + offset[s].y * v);
                Hit h;
                if (!geometry.intersect(p.origin, dir, spec.max_range_m, h.s)) continue;
                h.weight = weight[s];
                h.energy = weight[s] * reflectance(h.s.surface) * std::abs(glm::dot(h.s.normal, dir));
                // Along the pulse's axis: the range a sub-ray's hit reads.
                h.s.t *= glm::dot(dir, d);
                if (h.s.surface == SurfaceClass::Ground) ground += weight[s];
                hits[count++] = h;
            }
            ground_energy[std::size_t(b)] += ground;
            if (count == 0) continue;
            for (std::uint32_t k = 1; k < count; ++k)  // insertion sort by range: at most kSubRays hits
                for (std::uint32_t j = k; j > 0 && hits[j].s.t < hits[j - 1].s.t; --j) std::swap(hits[j], hits[j - 1]);
            // Returns: runs of hits whose gaps are under the pulse's separation.
            std::array<std::pair<std::uint32_t, std::uint32_t>, kSubRays> runs{};
            std::uint32_t nruns = 0;
            for (std::uint32_t k = 0; k < count; ++k) {
                if (k == 0 || hits[k].s.t - hits[k - 1].s.t >= spec.return_separation_m) runs[nruns++] = {k, k + 1};
                else runs[nruns - 1].second = k + 1;
            }
            const auto kept = std::min<std::uint32_t>(nruns, std::uint32_t(max_returns));
            bool any_ground = false;
            for (std::uint32_t r = 0; r < kept; ++r) {
                const bool write = spec.returns == scene::Returns::All || (spec.returns == scene::Returns::First && r == 0) ||
                                   (spec.returns == scene::Returns::Last && r + 1 == kept);
                float e = 0.0f, range = 0.0f, wsum = 0.0f;
                std::uint32_t best = runs[r].first;
                for (std::uint32_t k = runs[r].first; k < runs[r].second; ++k) {
                    e += hits[k].energy;
                    wsum += hits[k].weight;
                    range += hits[k].weight * hits[k].s.t;
                    if (hits[k].energy > hits[best].energy) best = k;
                }
                range /= wsum;
                const Surface& s = hits[best].s;
                any_ground = any_ground || s.surface == SurfaceClass::Ground;
                if (!write) continue;
                ScanPoint q;
                const float noise =
                    spec.range_noise_m > 0.0f ? spec.range_noise_m * gaussian((std::uint64_t(spec.seed) << 40) ^ (i * 16 + r)) : 0.0f;
                q.position = p.origin + d * (range + noise);
                q.normal = s.normal;
                q.gps_time = p.gps_time;
                q.scan_angle_deg = p.scan_angle_deg;
                q.tree = s.tree;
                q.species = static_cast<std::uint16_t>(s.species);
                q.intensity = static_cast<std::uint16_t>(std::lround(std::clamp(e, 0.0f, 1.0f) * 65535.0f));
                q.source = p.source;
                q.return_number = static_cast<std::uint8_t>(r + 1);
                q.returns = static_cast<std::uint8_t>(kept);
                q.surface = s.surface;
                q.scan_direction = p.scan_direction;
                q.edge = p.edge;
                if (s.surface == SurfaceClass::Ground) {
                    q.classification = 2;
                } else if (spec.classification == scene::PointClasses::Sylva) {
                    q.classification = s.surface == SurfaceClass::Trunk ? 64 : s.surface == SurfaceClass::Branch ? 65 : 66;
                } else {
                    const float above = q.position.y - terrain.height(q.position.x, q.position.z);
                    q.classification = above < 0.5f ? 3 : above < 2.0f ? 4 : 5;
                }
                pts.push_back(q);
            }
            if (any_ground) ++ground_pulses[std::size_t(b)];
        }
    }
    std::size_t total = 0;
    for (const auto& p : parts) total += p.size();
    out.points.reserve(total);
    for (auto& p : parts) {
        out.points.insert(out.points.end(), p.begin(), p.end());
        std::vector<ScanPoint>().swap(p);
    }
    out.stats.pulses = n;
    out.stats.rays = n * subs;
    out.stats.points = out.points.size();
    out.stats.sub_rays = subs;
    double ge = 0.0;
    for (std::size_t b = 0; b < ground_pulses.size(); ++b) {
        out.stats.ground_pulses += ground_pulses[b];
        ge += ground_energy[b];
    }
    out.stats.ground_energy = n ? ge / double(n) : 0.0;
    out.stats.geometry = geometry.stats();
    out.stats.cast_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace sylva::lidar
