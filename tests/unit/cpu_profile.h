#pragma once
// A device profile without a device, for the unit tests that plan scenes: lavapipe's name and
// caps (tessellation to level 8, a 2 GiB heap), one bark exemplar ("furrowed") in the default
// tile configuration, the shipped leaf cloud's 300 triangles.
#include "sylva/frame/scene_plan.h"

namespace sylva::test {

inline frame::DeviceProfile cpu_profile() {
    frame::DeviceProfile d;
    d.caps.name = "llvmpipe";
    d.caps.is_cpu = true;
    d.caps.tessellation = true;
    d.caps.max_tessellation_level = 8;
    d.caps.heap_bytes = 2ull << 30;
    d.bark.exemplars = {"furrowed"};
    d.bark.configs = {texture::WangParams{64, 2, 2, 1}};
    d.leaf_triangles = 300;
    return d;
}

}  // namespace sylva::test
