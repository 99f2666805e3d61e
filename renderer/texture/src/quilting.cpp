// Image quilting (Efros & Freeman 2001): minimum-error boundary cuts (see quilting.h).
#include "sylva/texture/quilting.h"

#include <algorithm>
#include <limits>

namespace sylva::texture {

std::vector<int> min_error_cut(const std::vector<float>& e, int rows, int cols) {
    std::vector<float> E(e.size());
    auto idx = [cols](int i, int j) { return std::size_t(i) * std::size_t(cols) + std::size_t(j); };
    for (int j = 0; j < cols; ++j) E[idx(0, j)] = e[idx(0, j)];
    for (int i = 1; i < rows; ++i)
        for (int j = 0; j < cols; ++j) {
            float best = E[idx(i - 1, j)];
            if (j > 0) best = std::min(best, E[idx(i - 1, j - 1)]);
            if (j + 1 < cols) best = std::min(best, E[idx(i - 1, j + 1)]);
            E[idx(i, j)] = e[idx(i, j)] + best;
        }
    std::vector<int> cut(static_cast<std::size_t>(rows));
    int j = 0;
    for (int k = 1; k < cols; ++k)
        if (E[idx(rows - 1, k)] < E[idx(rows - 1, j)]) j = k;
    cut[std::size_t(rows - 1)] = j;
    for (int i = rows - 1; i > 0; --i) {
        int best = j;
        for (int k : {j - 1, j + 1})
            if (k >= 0 && k < cols && E[idx(i - 1, k)] < E[idx(i - 1, best)]) best = k;
        j = best;
        cut[std::size_t(i - 1)] = j;
    }
    return cut;
}

float cut_cost(const std::vector<float>& e, int cols, const std::vector<int>& cut) {
    float s = 0.0f;
    for (std::size_t i = 0; i < cut.size(); ++i) s += e[i * std::size_t(cols) + std::size_t(cut[i])];
    return s;
}

Image crop(const Image& ex, int x, int y, int w, int h) {
    Image out(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) out.at(i, j) = ex.wrap(x + i, y + j);
    return out;
}

void place_block(Image& canvas, const Image& block, int x0, int y0, int left, int top) {
    const int w = block.width, h = block.height;
    auto diff = [&](int i, int j) {
        const glm::vec3 d = canvas.at(x0 + i, y0 + j) - block.at(i, j);
        return glm::dot(d, d);
    };
    // keep_left[j]: canvas kept for columns < cut in row j; keep_top[i]: rows < cut in column i.
    std::vector<int> vcut(std::size_t(h), 0), hcut(std::size_t(w), 0);
    if (left > 0) {
        std::vector<float> e(std::size_t(h) * std::size_t(left));
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < left; ++i) e[std::size_t(j) * std::size_t(left) + std::size_t(i)] = diff(i, j);
        vcut = min_error_cut(e, h, left);
    }
    if (top > 0) {
        // Transposed: rows of the error surface run along x.
        std::vector<float> e(std::size_t(w) * std::size_t(top));
        for (int i = 0; i < w; ++i)
            for (int j = 0; j < top; ++j) e[std::size_t(i) * std::size_t(top) + std::size_t(j)] = diff(i, j);
        hcut = min_error_cut(e, w, top);
    }
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const bool keep = (left > 0 && i < vcut[std::size_t(j)]) || (top > 0 && j < hcut[std::size_t(i)]);
            if (!keep) canvas.at(x0 + i, y0 + j) = block.at(i, j);
        }
}

}  // namespace sylva::texture
