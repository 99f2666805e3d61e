#pragma once
// Sylva's own pseudo-random numbers. std:: distributions differ between standard libraries,
// so every random draw of the model goes through these types: the same seed gives the same
// sequence, and the same trees, on every machine and compiler.
#include <cstdint>

namespace sylva::model {

// SplitMix64 step: a strong 64-bit mixer, used to derive independent seeds (per tree, per
// element) from one scene seed.
std::uint64_t splitmix64(std::uint64_t x);

// Derive a child seed from a parent seed and a salt (index, purpose tag).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t salt);

// PCG32 (O'Neill, PCG-XSH-RR 64/32).
class Pcg32 {
public:
    explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 0x5eed);

    std::uint32_t next_u32();
    // Uniform in [0, 1): 24 random bits, exactly representable as float.
    float uniform01();
    // Uniform in [lo, hi). Always consumes exactly one draw, so the sequence of later draws
    // does not depend on parameter values (lo == hi included).
    float uniform(float lo, float hi);
    // Unbiased integer in [0, n), n > 0 (Lemire's method with rejection).
    std::uint32_t below(std::uint32_t n);

private:
    std::uint64_t state_;
    std::uint64_t inc_;
};

}  // namespace sylva::model
