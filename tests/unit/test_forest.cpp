#include <gtest/gtest.h>

#include "sylva/model/error.h"
#include "sylva/model/forest.h"

using namespace sylva::model;

namespace {
ForestSpec spec(std::uint32_t n) {
    ForestSpec s;
    s.seed = 11;
    s.trees = n;
    s.width_m = 60.0f;
    s.depth_m = 40.0f;
    s.min_spacing_m = 3.0f;
    s.species = {{0, 1.0f}, {1, 2.0f}, {2, 1.0f}};
    return s;
}
}  // namespace

TEST(Forest, PlantsNonOverlappingTreesInsideTheArea) {
    const auto trees = plant_forest(spec(120));
    ASSERT_EQ(trees.size(), 120u);
    for (std::size_t i = 0; i < trees.size(); ++i) {
        EXPECT_LE(std::abs(trees[i].position.x), 30.0f);
        EXPECT_LE(std::abs(trees[i].position.z), 20.0f);
        EXPECT_GE(trees[i].scale, 0.85f);
        EXPECT_LE(trees[i].scale, 1.15f);
        for (std::size_t j = 0; j < i; ++j)
            EXPECT_GE(glm::length(trees[i].position - trees[j].position), 3.0f) << i << " " << j;
    }
}

TEST(Forest, DeterministicAndSeedDependent) {
    const auto a = plant_forest(spec(50));
    const auto b = plant_forest(spec(50));
    auto other = spec(50);
    other.seed = 12;
    const auto c = plant_forest(other);
    int differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].position, b[i].position);
        EXPECT_EQ(a[i].seed, b[i].seed);
        EXPECT_EQ(a[i].species, b[i].species);
        differ += a[i].position != c[i].position;
    }
    EXPECT_GT(differ, 45);
}

TEST(Forest, SpreadsOverTheWholeAreaAndMixesSpecies) {
    const auto trees = plant_forest(spec(150));
    int quadrant[4] = {};
    int species[3] = {};
    for (const auto& t : trees) {
        ++quadrant[(t.position.x > 0) + 2 * (t.position.z > 0)];
        ++species[t.species];
    }
    for (int q : quadrant) EXPECT_GT(q, 22);
    EXPECT_GT(species[1], species[0]);  // weight 2 against 1
    EXPECT_GT(species[0], 15);
    EXPECT_GT(species[2], 15);
}

TEST(Forest, TooManyTreesForTheAreaIsAClearError) {
    auto s = spec(1000);
    s.width_m = 20.0f;
    s.depth_m = 20.0f;
    try {
        plant_forest(s);
        FAIL();
    } catch (const ModelError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("cannot plant 1000 trees"), std::string::npos) << m;
        EXPECT_NE(m.find("20 x 20 m"), std::string::npos) << m;
    }
}

TEST(Forest, BadSpecsAreRefused) {
    auto zero = spec(0);
    EXPECT_THROW(plant_forest(zero), ModelError);
    auto many = spec(kMaxTreesPerForest + 1);
    EXPECT_THROW(plant_forest(many), ModelError);
    auto area = spec(5);
    area.width_m = -1.0f;
    EXPECT_THROW(plant_forest(area), ModelError);
    auto none = spec(5);
    none.species.clear();
    EXPECT_THROW(plant_forest(none), ModelError);
}
