// Undergrowth: where its plants stand (world-anchored, seeded), how many, which kinds under
// and away from the canopy, and their sway.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "sylva/model/undergrowth.h"

namespace sylva {
namespace {

model::UndergrowthView view_at(glm::vec3 camera, float time = 0.0f, float wind = 0.0f) {
    model::UndergrowthView v;
    v.camera = camera;
    v.wind.strength = wind;
    v.wind.gustiness = 0.5f;
    v.time = time;
    v.previous_time = time - 1.0f / 12.0f;
    return v;
}

TEST(Undergrowth, PlantsStayWhereTheyAreAsTheCameraMoves) {
    const model::UndergrowthSpec spec{1.5f, 30.0f, 9};
    const model::Terrain land;
    const model::CanopyCover open;
    std::vector<model::UndergrowthCard> a, b;
    model::select_undergrowth(spec, land, open, view_at({0.0f, 1.7f, 0.0f}), a);
    model::select_undergrowth(spec, land, open, view_at({3.0f, 1.7f, -2.0f}), b);
    std::map<std::pair<float, float>, float> at;
    for (const auto& c : b) at[{c.base_height.x, c.base_height.z}] = c.shape.y;
    std::size_t shared = 0;
    for (const auto& c : a) {
        if (glm::length(glm::vec2(c.base_height.x, c.base_height.z)) > 15.0f) continue;
        const auto it = at.find({c.base_height.x, c.base_height.z});
        ASSERT_NE(it, at.end()) << "a plant 15 m from the first camera is missing from the second view";
        EXPECT_EQ(it->second, c.shape.y) << "and is of the same kind";
        ++shared;
    }
    EXPECT_GT(shared, 800u);
    // Another seed, other places.
    std::vector<model::UndergrowthCard> c;
    model::select_undergrowth({1.5f, 30.0f, 10}, land, open, view_at({0.0f, 1.7f, 0.0f}), c);
    EXPECT_NE(c.front().base_height.x, a.front().base_height.x);
}

TEST(Undergrowth, DensityInTheOpenAndHalfUnderAClosedCanopy) {
    const model::Terrain land;
    std::vector<model::UndergrowthCard> cards;
    model::select_undergrowth({2.0f, 40.0f, 3}, land, model::CanopyCover(), view_at({0.0f, 1.7f, 0.0f}), cards);
    std::size_t near = 0;
    for (const auto& c : cards) near += glm::length(glm::vec2(c.base_height.x, c.base_height.z)) < 25.0f ? 1 : 0;
    const double per_m2 = double(near) / (3.14159265 * 25.0 * 25.0);
    EXPECT_NEAR(per_m2, 2.0, 0.2);
    // A dense canopy of trees 6 m apart with crowns of 5 m: fewer plants, ferns and seedlings.
    std::vector<model::TreeData> trees;
    for (int z = -8; z <= 8; ++z)
        for (int x = -8; x <= 8; ++x) {
            model::TreeData t;
            t.crown = glm::vec4(6.0f * float(x), 12.0f, 6.0f * float(z), 5.0f);
            t.base = glm::vec4(6.0f * float(x), 0.0f, 6.0f * float(z), 0.3f);
            t.lod.z = 5.0f;
            trees.push_back(t);
        }
    const model::CanopyCover canopy(trees);
    EXPECT_FLOAT_EQ(canopy.cover(3.0f, 3.0f), 1.0f);
    EXPECT_FLOAT_EQ(canopy.cover(200.0f, 3.0f), 0.0f);
    EXPECT_TRUE(canopy.near_trunk(6.1f, 0.0f, 0.4f));
    std::vector<model::UndergrowthCard> shaded;
    model::select_undergrowth({2.0f, 40.0f, 3}, land, canopy, view_at({0.0f, 1.7f, 0.0f}), shaded);
    std::size_t near_shaded = 0, grass_open = 0, grass_shaded = 0, fern_open = 0, fern_shaded = 0;
    for (const auto& c : shaded) {
        if (glm::length(glm::vec2(c.base_height.x, c.base_height.z)) >= 25.0f) continue;
        ++near_shaded;
        grass_shaded += c.shape.y == 0.0f;
        fern_shaded += c.shape.y == 1.0f;
        for (const auto& t : trees)
            EXPECT_GT(glm::length(glm::vec2(c.base_height.x - t.base.x, c.base_height.z - t.base.z)), 0.7f) << "not on a trunk";
    }
    for (const auto& c : cards) {
        grass_open += c.shape.y == 0.0f;
        fern_open += c.shape.y == 1.0f;
    }
    EXPECT_LT(double(near_shaded), 0.7 * double(near));
    EXPECT_GT(grass_open, 3 * fern_open) << "grass in the open";
    EXPECT_GT(fern_shaded, 2 * grass_shaded) << "ferns in the shade";
}

TEST(Undergrowth, NoneWhenOffOrOutOfReach) {
    std::vector<model::UndergrowthCard> cards;
    model::select_undergrowth({0.0f, 30.0f, 3}, model::Terrain(), model::CanopyCover(), view_at({0.0f, 1.7f, 0.0f}), cards);
    EXPECT_TRUE(cards.empty());
    model::select_undergrowth({2.0f, 30.0f, 3}, model::Terrain(), model::CanopyCover(), view_at({0.0f, 120.0f, 0.0f}), cards);
    EXPECT_TRUE(cards.empty()) << "an aerial camera is beyond the reach";
}

TEST(Undergrowth, SwaysInTheWindNotInCalm) {
    std::vector<model::UndergrowthCard> calm, windy;
    model::select_undergrowth({1.0f, 20.0f, 3}, model::Terrain(), model::CanopyCover(), view_at({0.0f, 1.7f, 0.0f}, 2.0f, 0.0f), calm);
    model::select_undergrowth({1.0f, 20.0f, 3}, model::Terrain(), model::CanopyCover(), view_at({0.0f, 1.7f, 0.0f}, 2.0f, 6.0f), windy);
    ASSERT_EQ(calm.size(), windy.size());
    double moved = 0.0, changed = 0.0;
    for (std::size_t i = 0; i < calm.size(); ++i) {
        EXPECT_EQ(calm[i].sway, glm::vec4(0.0f));
        moved += glm::length(glm::vec2(windy[i].sway));
        changed += glm::length(glm::vec2(windy[i].sway) - glm::vec2(windy[i].sway.z, windy[i].sway.w));
        EXPECT_LE(glm::length(glm::vec2(windy[i].sway)), 0.35f * windy[i].base_height.w + 1e-5f);
    }
    EXPECT_GT(moved / double(calm.size()), 0.02) << "tops bend along the wind";
    EXPECT_GT(changed / double(calm.size()), 0.001) << "and move between frames";
}

}  // namespace
}  // namespace sylva
