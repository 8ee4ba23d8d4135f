#version 460
// The G-buffer's fragment shader for scenes without a clear coat: 5 colour attachments. Body:
// passes/gbuffer_frag_body.glsl.
#extension GL_GOOGLE_include_directive : require
#include "passes/gbuffer_frag_body.glsl"
