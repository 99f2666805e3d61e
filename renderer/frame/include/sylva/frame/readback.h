#pragma once
// Readback: what a frame copies back from the device and draws for it, decided by the output
// it is encoded into (image::Delivery), never by the scene. No Vulkan.
#include "sylva/scene/scene.h"

namespace sylva::frame {

struct Readback {
    bool colour8 = true;        // the 8-bit sRGB frame tone-mapped on the device (PNG, JPEG, WebP, GIF)
    bool linear = true;         // the linear half colour (EXR; tests measuring radiance)
    bool aux = true;            // depth and tree id (EXR, the bundle; one sample only)
    bool ground_truth = false;  // with aux: the normal and motion targets and per-tree coverage
    bool tree_boxes = false;    // each frame's posed tree boxes (the bundle's metadata)
    bool rasters = false;       // a LiDAR scan's canopy rasters (the scan's tar)
    bool model = false;         // no frame: the forest itself as glTF (output.format glb)
};

// Everything, for tools and tests that read whatever a frame has: both colours and the aux
// targets, the ground truth when the scene's output would use it (output.format tar, or
// normal or motion among output.channels), the tree boxes for tar.
Readback read_everything(const scene::SceneSpec& spec);

}  // namespace sylva::frame
