#version 460
// The G-buffer's fragment shader for scenes with a clear coat (formats::hasClearcoat): 6 colour
// attachments, the sixth gbuffer.coat. Body: passes/gbuffer_frag_body.glsl.
#extension GL_GOOGLE_include_directive : require
#define CAUSTICS_GBUFFER_COAT 1
#include "passes/gbuffer_frag_body.glsl"
