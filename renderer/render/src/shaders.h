#pragma once
// SPIR-V embedded at build time (renderer/render/CMakeLists.txt).
#include <cstddef>

#define SYLVA_SHADER(name)                    \
    extern const unsigned char name[];        \
    extern const std::size_t name##_size;
SYLVA_SHADER(kBranchVert)
SYLVA_SHADER(kBranchTessVert)
SYLVA_SHADER(kBranchTesc)
SYLVA_SHADER(kBranchTese)
SYLVA_SHADER(kBranchFragAux)
SYLVA_SHADER(kBranchVertAux)
SYLVA_SHADER(kBranchTessVertAux)
SYLVA_SHADER(kBranchTescAux)
SYLVA_SHADER(kBranchTeseAux)
SYLVA_SHADER(kLeavesVertAux)
SYLVA_SHADER(kImpostorVertAux)
SYLVA_SHADER(kBranchFrag)
SYLVA_SHADER(kGroundVert)
SYLVA_SHADER(kGroundFragAux)
SYLVA_SHADER(kGroundFrag)
SYLVA_SHADER(kLeavesVert)
SYLVA_SHADER(kLeavesFragAux)
SYLVA_SHADER(kLeavesFrag)
SYLVA_SHADER(kLeavesBakeVert)
SYLVA_SHADER(kLeavesBakeFrag)
SYLVA_SHADER(kImpostorVert)
SYLVA_SHADER(kImpostorFragAux)
SYLVA_SHADER(kImpostorFrag)
SYLVA_SHADER(kSkyVert)
SYLVA_SHADER(kSkyFragAux)
SYLVA_SHADER(kSkyFrag)
SYLVA_SHADER(kToneVert)
SYLVA_SHADER(kToneFrag)
SYLVA_SHADER(kBranchShadowVert)
SYLVA_SHADER(kLeavesShadowVert)
SYLVA_SHADER(kLeavesShadowFrag)
SYLVA_SHADER(kImpostorShadowVert)
SYLVA_SHADER(kImpostorShadowFrag)
SYLVA_SHADER(kGroundOcclusionVert)
SYLVA_SHADER(kGroundOcclusionFrag)
#undef SYLVA_SHADER
