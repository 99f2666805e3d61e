// Device policy: the default tessellation and element level of detail of a device, from
// its caps alone (see device_caps.h).
#include <algorithm>

#include "sylva/frame/device_caps.h"

namespace sylva::render {

model::TessellationParams default_tessellation(const DeviceCaps& device) {
    model::TessellationParams t;
    if (device.is_cpu) {
        t.max_level = 4.0f;
        t.full_detail_distance = 3.0f;
        t.half_distance = 4.0f;
        t.lod_distance = 12.0f;
    } else {
        t.max_level = 16.0f;
        t.full_detail_distance = 8.0f;
        t.half_distance = 12.0f;
        t.lod_distance = 60.0f;
    }
    t.max_level = std::min(t.max_level, static_cast<float>(device.max_tessellation_level));
    if (!device.tessellation) t.max_level = 1.0f;
    return t;
}

LodPolicy default_lod(const DeviceCaps& device) {
    LodPolicy l;
    l.coarse_px = device.is_cpu ? 6.0f : 3.0f;
    l.cull_px = device.is_cpu ? 1.0f : 0.25f;
    return l;
}

}  // namespace sylva::render
