// The per-frame pose allocates nothing once its buffers have grown to the forest's size.
// Its own executable: it replaces the global operator new to count allocations.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "sylva/model/forest.h"
#include "sylva/model/frame_instances.h"
#include "test_support.h"

namespace {
std::atomic<std::size_t> g_allocations{0};
}

void* operator new(std::size_t n) {
    ++g_allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace sylva;

TEST(PoseAllocations, NoneAfterTheFirstFrame) {
    model::ForestSpec fs;
    fs.trees = 100;
    fs.width_m = fs.depth_m = 80.0f;
    fs.species = {{0, 1.0f}, {1, 1.0f}, {2, 1.0f}};
    const auto placements = model::plant_forest(fs);
    std::vector<model::Tree> trees;
    std::vector<model::RestPose> rest;
    std::size_t elements = 0;
    for (const auto& p : placements) {
        const auto& rules = test::default_species().species()[static_cast<std::size_t>(p.species)];
        trees.push_back(model::grow_tree(test::default_elements(), rules, p.species, p.seed));
        rest.push_back(model::make_rest_pose(test::default_elements(), rules, trees.back()));
        elements += trees.back().instances.size();
    }
    model::Wind wind;
    wind.strength = 8.0f;
    wind.gustiness = 0.6f;
    wind.turbulence = 0.3f;
    model::FrameInstances frame;
    frame.pose(test::default_elements(), {trees, placements, rest, wind, 0.0f});
    const std::size_t before = g_allocations;
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kFrames = 20;
    for (int i = 1; i <= kFrames; ++i) frame.pose(test::default_elements(), {trees, placements, rest, wind, 0.05f * float(i)});
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / kFrames;
    EXPECT_EQ(g_allocations - before, 0u);
    std::printf("pose: %zu trees, %zu elements, %zu joints: %.2f ms a frame (%.0f ns an element)\n", trees.size(), elements,
                frame.palette().size(), ms, ms * 1e6 / double(elements));
}
