#version 460
// light_maps: the caustic visibility map of every light view of one texture array
// (method.md, "Illumination caustics"). One invocation per texel (res x res x layers).
//
// DEVIATION from the method (docs/runtime.md, "Caustic tracing"): the map is ray traced, not
// rasterized: each texel traces the view's ray through its centre and records the FIRST hit only
// if it is a specular/mixed instance this view covers (same texels as a rasterization of those
// instances, plus occlusion by diffuse geometry in front of them).
// Host binds: set 0 (passes/caustic_scene.glsl): TLAS, scene buffers, light views, maps (storage,
// GENERAL), layer -> view table, view-instance bitsets; push constants CausticPush.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(location = 0) rayPayloadEXT CausticHit hit;

void main() {
  uvec3 id = gl_LaunchIDEXT;
  ivec3 texel = ivec3(id);
  uint view = layerViews[id.z];
  vec4 pos = vec4(0.0);
  vec4 nrm = vec4(0.0);
  uint mat = 0u;
  if (view != kCausticNoView && lightViews[view].rayBudget > 0u) {
    GpuLightView v = lightViews[view];
    vec3 origin, dir;
    texelRay(v, texelNdc(id.xy, pc.resolution), origin, dir);
    hit.t = -1.0;
    traceRayEXT(sceneTlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, origin, 1e-4, dir, 1e30, 0);
    if (hit.t > 0.0 && viewCoversInstance(view, hit.instance) &&
        materials[hit.material].materialClass != kMaterialDiffuse) {
      pos = vec4(hit.position, 1.0);
      nrm = vec4(hit.normal, 0.0);
      mat = hit.material + 1u;
    }
  }
  imageStore(mapPosition, texel, pos);
  imageStore(mapNormal, texel, nrm);
  imageStore(mapMaterial, texel, uvec4(mat));
}
