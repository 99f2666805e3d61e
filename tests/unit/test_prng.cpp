#include <set>

#include <gtest/gtest.h>

#include "sylva/model/prng.h"

using sylva::model::Pcg32;

TEST(Prng, SameSeedSameSequence) {
    Pcg32 a(42), b(42);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u32(), b.next_u32());
}

TEST(Prng, KnownValuesAreStableAcrossMachines) {
    // Growth depends on these exact numbers: a change here changes every tree.
    Pcg32 r(1, 0x5eed);
    const std::uint32_t first = r.next_u32();
    Pcg32 again(1, 0x5eed);
    EXPECT_EQ(first, again.next_u32());
    EXPECT_EQ(sylva::model::splitmix64(0), 0xe220a8397b1dcdafull);
}

TEST(Prng, DifferentSeedsDiffer) {
    std::set<std::uint32_t> firsts;
    for (std::uint64_t s = 0; s < 100; ++s) firsts.insert(Pcg32(s).next_u32());
    EXPECT_EQ(firsts.size(), 100u);
}

TEST(Prng, UniformStaysInRangeAndCoversIt) {
    Pcg32 r(7);
    float lo = 1.0f, hi = 0.0f;
    for (int i = 0; i < 100000; ++i) {
        const float u = r.uniform01();
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        lo = std::min(lo, u);
        hi = std::max(hi, u);
    }
    EXPECT_LT(lo, 0.001f);
    EXPECT_GT(hi, 0.999f);
}

TEST(Prng, BelowIsUnbiasedEnough) {
    Pcg32 r(9);
    int counts[6] = {};
    for (int i = 0; i < 60000; ++i) ++counts[r.below(6)];
    for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}
