// What the C++ renderer and the GLSL shaders share: descriptor sets and bindings,
// push-constant offsets, array limits. Included by both (GLSL through
// GL_GOOGLE_include_directive, C++ by renderer/render/src/gpu_types.h), so a number
// changed here changes on both sides. Plain #defines only: the GLSL preprocessor's subset.
#ifndef SYLVA_SHADERS_SHARED_H
#define SYLVA_SHADERS_SHARED_H

// Set 0: per frame.
#define SYLVA_SET_FRAME 0
#define SYLVA_BINDING_FRAME 0       // uniform Frame (std140; frame.glsl, FrameUniforms)
#define SYLVA_BINDING_INSTANCES 1   // model::InstanceData[]
#define SYLVA_BINDING_PALETTE 2     // model::JointPose[]
#define SYLVA_BINDING_QUADS 4       // QuadData[] of every element mesh
#define SYLVA_BINDING_CLOUDS 5      // model::FoliageData[]
#define SYLVA_BINDING_SHADOW_MAP 6  // the shadow cascades (sampler2DArrayShadow)
#define SYLVA_BINDING_CASTERS 7     // the shadow pass's caster indices (records, clouds)
#define SYLVA_BINDING_TREES 8       // model::TreeData[]: crowns and trunk bases
#define SYLVA_BINDING_GROUND_AO 9   // the ground occlusion map (sampler2D, top-down)
// The previous frame's pose (motion, SYLVA_AUX): records aligned with this frame's, its
// joint palette and leaf clouds.
#define SYLVA_BINDING_PREV_INSTANCES 10
#define SYLVA_BINDING_PREV_PALETTE 11
#define SYLVA_BINDING_PREV_CLOUDS 12
// Per-tree coverage (SYLVA_AUX, the bundle's occluded fraction): per pixel the ids of up to
// SYLVA_COVERAGE_SLOTS distinct trees drawn there, seen or hidden; then a count of pixels
// where more trees met.
#define SYLVA_BINDING_COVERAGE 13
#define SYLVA_COVERAGE_SLOTS 6
// Trees drawn whole (model::FarTreeData[]), the bakes they wear (per species ·
// representatives + k: extents and atlas layer), and the bakes' atlases: albedo and class
// (sRGB RGBA8), the depth offset along the bake direction (R8).
#define SYLVA_BINDING_FAR_TREES 14
#define SYLVA_BINDING_FAR_BAKES 15
#define SYLVA_BINDING_FAR_ALBEDO 16
#define SYLVA_BINDING_FAR_SURFACE 17
#define SYLVA_BINDING_CLOUD_ORDER 18  // the view's leaf clouds in drawing order (frame::CloudOrder)
// The terrain (model::Terrain): its heights (R32F, one texel a sample, read by texelFetch)
// and the view's ground patches (model::TerrainPatch as ivec4: origin x, z in lattice
// cells, level, the coarser edges).
#define SYLVA_BINDING_TERRAIN_HEIGHTS 19
#define SYLVA_BINDING_TERRAIN_PATCHES 20
// The view's undergrowth (model::UndergrowthCard[]) and its card art (sampler2DArray, a
// layer a model::UndergrowthKind).
#define SYLVA_BINDING_UNDERGROWTH 21
#define SYLVA_BINDING_UNDERGROWTH_ART 22
// Set 1: the bark tile configuration the scene chose.
#define SYLVA_SET_BARK 1
#define SYLVA_BINDING_BARK_TILES 0
// Set 2: foliage.
#define SYLVA_SET_FOLIAGE 2
#define SYLVA_BINDING_LEAF_TEXTURE 0
#define SYLVA_BINDING_IMPOSTORS 1
// The tone map pass's own layout: set 0 the linear colour it reads.
#define SYLVA_SET_TONE 0
#define SYLVA_BINDING_TONE_INPUT 0

// Push constants (byte offsets): tessellation parameters (tessellation stages), the bark
// draw (fragment: first quad, primitives a quad), the impostor layer being baked (vertex).
// Specialization constants (vk::GraphicsPipelineDesc::specialization, by id).
#define SYLVA_SPEC_FISHEYE 0  // the frame's camera is a fisheye (projection.glsl; gpu::Config::fisheye)

#define SYLVA_PUSH_TESSELLATION_OFFSET 0
#define SYLVA_PUSH_TESSELLATION_SIZE 20
#define SYLVA_PUSH_BARK_OFFSET 32
#define SYLVA_PUSH_BARK_SIZE 8
#define SYLVA_PUSH_BAKE_OFFSET 48
#define SYLVA_PUSH_BAKE_SIZE 4
// The shadow pass (vertex, fragment): the cascade being drawn.
#define SYLVA_PUSH_SHADOW_OFFSET 52
#define SYLVA_PUSH_SHADOW_SIZE 4
// The tone map pass (fragment): exposure.
#define SYLVA_PUSH_TONE_OFFSET 0
#define SYLVA_PUSH_TONE_SIZE 4

// Species the frame uniforms carry colours for: a renderer refuses a species library of
// more (instances index these arrays by species).
#define SYLVA_MAX_SPECIES 16
// The ground's patches (ground.vert): cells a side (model::TerrainLod::kPatchCells).
#define SYLVA_TERRAIN_PATCH_CELLS 8
// Impostor bake directions (1 or a 3×3 grid across the view).
#define SYLVA_MAX_IMPOSTOR_DIRECTIONS 9
// Whole-tree bakes: representatives a species (model::kRepresentativesPerSpecies), view
// directions (azimuths × elevations) and the texels of one direction's cell.
#define SYLVA_FAR_REPRESENTATIVES 8
#define SYLVA_FAR_AZIMUTHS 8
#define SYLVA_FAR_ELEVATIONS 3
#define SYLVA_FAR_CELL_W 64
#define SYLVA_FAR_CELL_H 128
// Shadow cascades (renderer/frame/include/sylva/frame/shadow.h, kMaxShadowCascades).
#define SYLVA_MAX_SHADOW_CASCADES 4
// The ground occlusion map's side in texels (gpu::kGroundOcclusionSize).
#define SYLVA_GROUND_OCCLUSION_SIZE 512

#endif
