#!/usr/bin/env python3
"""Reference values for tests/unit/test_prng.cpp, computed without Sylva's code.

PCG32 follows O'Neill's published minimal C implementation (pcg-random.org, pcg_basic.c:
pcg32_srandom_r and pcg32_random_r, PCG-XSH-RR 64/32); SplitMix64 follows Vigna's
splitmix64.c; below() is Lemire's nearly divisionless bounded integer. Python integers,
masked to 64 bits. The script checks itself against the published outputs (the pcg32-demo
sequence for initstate 42, initseq 54, and SplitMix64's first output from state 0), then
prints the values the test pins:

    python3 tests/unit/prng_reference.py
"""
M64 = (1 << 64) - 1
M32 = (1 << 32) - 1
PCG_MULT = 6364136223846793005


class Pcg32:
    def __init__(self, initstate, initseq):
        # pcg32_srandom_r
        self.state = 0
        self.inc = ((initseq << 1) | 1) & M64
        self.next_u32()
        self.state = (self.state + initstate) & M64
        self.next_u32()

    def next_u32(self):
        # pcg32_random_r
        old = self.state
        self.state = (old * PCG_MULT + self.inc) & M64
        xorshifted = (((old >> 18) ^ old) >> 27) & M32
        rot = old >> 59
        return ((xorshifted >> rot) | (xorshifted << ((-rot) & 31))) & M32

    def uniform01_numerator(self):
        # uniform01() is this / 2**24: the top 24 bits, exact in a float.
        return self.next_u32() >> 8

    def below(self, n):
        m = self.next_u32() * n
        low = m & M32
        if low < n:
            threshold = ((1 << 32) - n) % n
            while low < threshold:
                m = self.next_u32() * n
                low = m & M32
        return m >> 32


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M64
    return x ^ (x >> 31)


def derive_seed(seed, salt):
    # Sylva's own combination of SplitMix64 steps (prng.h).
    return splitmix64(splitmix64(seed) ^ ((salt * 0xD1B54A32D192ED03) & M64))


def u32s(rng, n):
    return ", ".join("0x%08xu" % rng.next_u32() for _ in range(n))


if __name__ == "__main__":
    demo = Pcg32(42, 54)
    assert [demo.next_u32() for _ in range(6)] == [
        0xA15C02B7, 0x7B47F409, 0xBA1D3330, 0x83D2F293, 0xBFA4784B, 0xCBED606E], "pcg32-demo"
    assert splitmix64(0) == 0xE220A8397B1DCDAF, "splitmix64.c"

    print("Pcg32(42, 54):", u32s(Pcg32(42, 54), 6))
    print("Pcg32(1, 0x5eed):", u32s(Pcg32(1, 0x5EED), 8))
    print("Pcg32(42) (stream 0x5eed):", u32s(Pcg32(42, 0x5EED), 4))
    print("Pcg32(0xdeadbeefcafef00d, 7):", u32s(Pcg32(0xDEADBEEFCAFEF00D, 7), 4))
    r = Pcg32(7, 0x5EED)
    print("Pcg32(7).uniform01() * 2^24:", ", ".join(str(r.uniform01_numerator()) for _ in range(4)))
    r = Pcg32(9, 0x5EED)
    print("Pcg32(9).below(6):", ", ".join(str(r.below(6)) for _ in range(8)))
    r = Pcg32(9, 0x5EED)
    print("Pcg32(9).below(0x80000001):", ", ".join(str(r.below(0x80000001)) for _ in range(5)),
          "then next_u32():", "0x%08xu" % r.next_u32())
    print("Pcg32(9) draws:", u32s(Pcg32(9, 0x5EED), 13))
    for x in (0, 1, 0x0123456789ABCDEF):
        print("splitmix64(0x%x) = 0x%016xull" % (x, splitmix64(x)))
    for s, t in ((0, 0), (1, 2), (42, 7)):
        print("derive_seed(%d, %d) = 0x%016xull" % (s, t, derive_seed(s, t)))
