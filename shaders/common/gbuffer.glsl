// One G-buffer texel decoded (docs/runtime.md, "Resources and formats"), for every pass that
// starts at the camera's first surface: shading and observation (common/pixel_trace.glsl) and the
// photon map's camera paths (passes/photon_map.rgen.glsl). The G-buffer holds the material as the
// raster pass evaluated it at the fragment's uv (common/material.glsl evalMaterial: every texture
// with its KHR_texture_transform, the clear coat's included), so the first event of every camera
// path sees the same textured material as the hits after it. Include after common/material.glsl
// (materials[]) and shared/optics.h.
#ifndef CAUSTICS_COMMON_GBUFFER_GLSL
#define CAUSTICS_COMMON_GBUFFER_GLSL

struct GbufferTexel {
  bool background;  // no surface (position.w <= 0)
  vec3 position;
  vec3 normal;       // unit shading normal (normal-mapped), on the side the camera sees
  vec3 coatNormal;   // the clear coat's unit normal (its own normal map or the vertex normal)
  uint material;     // index into materials[]
  bool frontSide;    // the camera sees the geometric front (outside of a closed mesh)
  MaterialSample m;  // textured base colour, metallic, roughness, transmission, coat, class
};

// position, normal, albedo, material: the four G-buffer images' texels at one pixel. The coat is
// not read here: a pixel whose material has a clear coat (hasGbufferCoat) takes it from
// gbuffer.coat with applyGbufferCoat.
GbufferTexel decodeGbuffer(vec4 position, vec4 normal, vec4 albedo, vec4 material) {
  GbufferTexel g;
  g.background = position.w <= 0.0 || material.w < 0.0;
  g.position = position.xyz;
  g.normal = g.background ? vec3(0.0, 0.0, 1.0) : normalize(normal.xyz);
  g.coatNormal = g.normal;
  g.material = g.background ? 0u : uint(normal.w + 0.5);
  g.frontSide = albedo.a > 0.5;
  g.m.baseColor = albedo.rgb;
  g.m.metallic = material.x;
  g.m.roughness = material.y;
  g.m.transmission = material.z;
  g.m.alpha = 1.0;
  g.m.clearcoat = 0.0;
  g.m.clearcoatRoughness = 0.0;
  g.m.materialClass = g.background ? kMaterialDiffuse : uint(material.w + 0.5);
  return g;
}

// Whether the texel's material has a clear coat, i.e. gbuffer.coat holds it at this pixel (the
// G-buffer writes the coat image only in scenes with a coat: runtime/passes GbufferPass).
bool hasGbufferCoat(GbufferTexel g) {
  return !g.background && materials[g.material].clearcoat > 0.0;
}

// The clear coat from gbuffer.coat's texel: (clearcoat, clearcoatRoughness) with their textures,
// and the coat normal (octahedral, on the camera's side like normal).
void applyGbufferCoat(inout GbufferTexel g, vec4 coat) {
  g.m.clearcoat = coat.x;
  g.m.clearcoatRoughness = coat.y;
  g.coatNormal = octDecode(coat.zw);
}

#endif  // CAUSTICS_COMMON_GBUFFER_GLSL
