// The undergrowth's card art, drawn with strokes at twice the size and box-filtered down (see
// undergrowth_cards.h).
#include "sylva/texture/undergrowth_cards.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace sylva::texture {

namespace {

// A canvas in [0, 1]² (x right, y up from the plant's foot), linear RGB and coverage.
struct Canvas {
    int n;
    std::vector<glm::vec4> px;
    explicit Canvas(int side) : n(side), px(std::size_t(side) * side, glm::vec4(0.0f)) {}
    // A disc of radius r at p, painted over what is there.
    void disc(glm::vec2 p, float r, glm::vec3 colour) {
        const float s = float(n);
        const int x0 = std::max(0, int((p.x - r) * s) - 1), x1 = std::min(n - 1, int((p.x + r) * s) + 1);
        const int y0 = std::max(0, int((p.y - r) * s) - 1), y1 = std::min(n - 1, int((p.y + r) * s) + 1);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const float d = glm::length(glm::vec2((float(x) + 0.5f) / s, (float(y) + 0.5f) / s) - p);
                const float a = std::clamp((r - d) * s + 0.5f, 0.0f, 1.0f);
                if (a <= 0.0f) continue;
                glm::vec4& c = px[std::size_t(n - 1 - y) * n + x];
                c = glm::vec4(glm::mix(glm::vec3(c), colour, a), std::max(c.w, a));
            }
    }
    // A stroke along the quadratic curve a → b (control c), its radius from ra to rb.
    void stroke(glm::vec2 a, glm::vec2 c, glm::vec2 b, float ra, float rb, glm::vec3 from, glm::vec3 to) {
        const float len = glm::length(c - a) + glm::length(b - c);
        const int steps = std::max(4, int(len * float(n) * 1.5f));
        for (int i = 0; i <= steps; ++i) {
            const float t = float(i) / float(steps);
            const glm::vec2 p = (1.0f - t) * (1.0f - t) * a + 2.0f * (1.0f - t) * t * c + t * t * b;
            disc(p, glm::mix(ra, rb, t), glm::mix(from, to, t));
        }
    }
};

// A tiny deterministic generator for the art (not the scene's: the art is fixed).
struct Lcg {
    std::uint32_t s;
    float next() {
        s = s * 1664525u + 1013904223u;
        return float(s >> 8) * (1.0f / 16777216.0f);
    }
    float in(float a, float b) { return a + (b - a) * next(); }
};

void grass(Canvas& cv) {
    Lcg r{7};
    for (int i = 0; i < 26; ++i) {
        const float x = r.in(0.3f, 0.7f), h = r.in(0.45f, 0.97f), lean = r.in(-0.28f, 0.28f);
        const glm::vec3 base(0.05f, 0.11f, 0.02f), tip = glm::vec3(0.22f, 0.30f, 0.07f) * r.in(0.8f, 1.2f);
        cv.stroke({x, 0.0f}, {x + 0.3f * lean, 0.55f * h}, {x + lean, h}, 0.012f, 0.002f, base, tip);
    }
}

void fern(Canvas& cv) {
    Lcg r{11};
    for (int f = 0; f < 7; ++f) {
        const float angle = glm::radians(-62.0f + 124.0f * (float(f) + r.in(0.2f, 0.8f)) / 7.0f);
        const float len = r.in(0.62f, 0.9f);
        const glm::vec2 a(0.5f, 0.0f), tip = a + len * glm::vec2(std::sin(angle), std::cos(angle) * 0.95f);
        const glm::vec2 droop = tip + glm::vec2(0.12f * std::sin(angle), -0.25f * len);
        const glm::vec2 c = a + 0.6f * (tip - a);
        const glm::vec3 stem(0.10f, 0.13f, 0.04f), leaf = glm::vec3(0.09f, 0.22f, 0.04f) * r.in(0.85f, 1.15f);
        cv.stroke(a, c, droop, 0.006f, 0.002f, stem, stem);
        // Pinnae: leaflets either side, shorter toward the tip.
        for (int k = 2; k < 18; ++k) {
            const float t = float(k) / 18.0f;
            const glm::vec2 p = (1.0f - t) * (1.0f - t) * a + 2.0f * (1.0f - t) * t * c + t * t * droop;
            const glm::vec2 tangent = glm::normalize(2.0f * (1.0f - t) * (c - a) + 2.0f * t * (droop - c));
            const glm::vec2 side(-tangent.y, tangent.x);
            const float l = 0.11f * len * (1.0f - t) + 0.015f;
            for (const float sgn : {-1.0f, 1.0f}) {
                const glm::vec2 e = p + sgn * side * l + tangent * 0.3f * l;
                cv.stroke(p, p + sgn * side * 0.5f * l + tangent * 0.1f * l, e, 0.011f * (1.0f - 0.5f * t), 0.004f, leaf, leaf * 1.1f);
            }
        }
    }
}

void bramble(Canvas& cv) {
    Lcg r{19};
    for (int s = 0; s < 6; ++s) {
        const float x = r.in(0.3f, 0.7f), h = r.in(0.5f, 0.85f), out = r.in(-0.45f, 0.45f);
        const glm::vec2 a(x, 0.0f), c(x + 0.3f * out, h * 1.2f), b(x + out, h * r.in(0.35f, 0.7f));
        const glm::vec3 cane(0.14f, 0.05f, 0.04f);
        cv.stroke(a, c, b, 0.008f, 0.004f, cane, cane);
        for (int k = 1; k <= 5; ++k) {
            const float t = float(k) / 5.5f;
            const glm::vec2 p = (1.0f - t) * (1.0f - t) * a + 2.0f * (1.0f - t) * t * c + t * t * b;
            const glm::vec3 leaf = glm::vec3(0.05f, 0.12f, 0.03f) * r.in(0.8f, 1.25f);
            for (int l = 0; l < 3; ++l) {  // leaves in threes
                const float ang = r.in(0.0f, 6.2831853f);
                const glm::vec2 d(std::cos(ang), std::sin(ang));
                cv.stroke(p, p + 0.03f * d, p + 0.075f * d, 0.02f, 0.008f, leaf, leaf * 0.9f);
            }
        }
    }
}

void seedling(Canvas& cv) {
    Lcg r{23};
    const glm::vec3 stem(0.16f, 0.11f, 0.06f);
    cv.stroke({0.5f, 0.0f}, {0.47f, 0.5f}, {0.52f, 0.95f}, 0.012f, 0.005f, stem, stem);
    for (int k = 0; k < 9; ++k) {
        const float t = 0.2f + 0.8f * float(k) / 9.0f;
        const glm::vec2 p(0.5f + 0.02f * std::sin(t * 4.0f), 0.95f * t);
        const float sgn = (k % 2) ? 1.0f : -1.0f, l = 0.22f * (1.1f - t) + 0.06f;
        const glm::vec3 leaf = glm::vec3(0.10f, 0.24f, 0.05f) * r.in(0.85f, 1.2f);
        const glm::vec2 e = p + glm::vec2(sgn * l, 0.35f * l);
        cv.stroke(p, p + glm::vec2(sgn * 0.3f * l, 0.25f * l), e, 0.004f, 0.003f, stem, leaf);
        cv.stroke(p + glm::vec2(sgn * 0.25f * l, 0.1f * l), p + glm::vec2(sgn * 0.6f * l, 0.35f * l), e, 0.03f * l / 0.25f, 0.008f, leaf,
                  leaf * 1.15f);
    }
}

std::uint8_t srgb8(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}

}  // namespace

std::vector<std::uint8_t> undergrowth_cards(std::uint32_t size) {
    const int big = int(size) * 2;
    std::vector<std::uint8_t> out(std::size_t(size) * size * 4 * 4);
    void (*draw[4])(Canvas&) = {grass, fern, bramble, seedling};
    for (int layer = 0; layer < 4; ++layer) {
        Canvas cv(big);
        draw[layer](cv);
        std::uint8_t* dst = out.data() + std::size_t(layer) * size * size * 4;
        for (std::uint32_t y = 0; y < size; ++y)
            for (std::uint32_t x = 0; x < size; ++x) {
                glm::vec4 sum(0.0f);
                float covered = 0.0f;
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const glm::vec4 c = cv.px[std::size_t(2 * y + j) * big + 2 * x + i];
                        sum += glm::vec4(glm::vec3(c) * c.w, c.w);
                        covered += c.w;
                    }
                const glm::vec3 rgb = covered > 0.0f ? glm::vec3(sum) / covered : glm::vec3(0.06f, 0.12f, 0.03f);
                std::uint8_t* t = dst + (std::size_t(y) * size + x) * 4;
                t[0] = srgb8(rgb.x);
                t[1] = srgb8(rgb.y);
                t[2] = srgb8(rgb.z);
                t[3] = static_cast<std::uint8_t>(std::lround(std::clamp(sum.w / 4.0f, 0.0f, 1.0f) * 255.0f));
            }
    }
    return out;
}

}  // namespace sylva::texture
