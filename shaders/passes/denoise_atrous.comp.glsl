#version 460
// Denoiser stage 2 (docs/runtime.md, "Denoising"): one edge-aware a-trous iteration (SVGF,
// Schied et al. 2017, eq. 1-5; Dammertz et al. 2010) on one caustic layer. 5x5 B3-spline taps
// h = (1/16, 1/4, 3/8, 1/4, 1/16) spaced stepSize px, weighted by
//   w_plane = exp(-|n_p . (x_q - x_p)| / (sigmaPlane z_p))     (same surface),
//   w_n     = max(0, n_p . n_q)^sigmaNormal,
//   w_l     = exp(-|l_p - l_q| / (sigmaLuminance sqrt(max(g3x3(var_p), var_q)) + eps)),
// c' = sum(h w c_q) / sum(h w) and var' = sum((h w)^2 var_q) / sum(h w)^2 (eq. 2); mirrored taps
// p + d, p - d share min(w) (exact on ramps). Focus lines survive because var is the variance of
// the temporal mean, so w_l tightens as history grows, the pairs keep a line's flanks from
// sliding toward the dark side, and a pixel whose std is below skipRelativeStd * l_p is left as
// it is (it stops filtering).
// Output is a convex combination of the input over the footprint: never brighter than its max.
// Host: set 0 = kDenoiseAtrousBinding*; push DenoiseAtrousPush; dispatch ceil(size / 8).
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "passes/denoise_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant, scalar) uniform Push {
  DenoiseAtrousPush pc;
};
layout(set = 0, binding = kDenoiseAtrousBindingInput, rgba32f) uniform readonly image2D src;
layout(set = 0, binding = kDenoiseAtrousBindingOutput, rgba32f) uniform writeonly image2D dst;
layout(set = 0, binding = kDenoiseAtrousBindingPosition, rgba32f) uniform readonly image2D position;
layout(set = 0, binding = kDenoiseAtrousBindingNormal, rgba16f) uniform readonly image2D normals;

const float kB3[3] = float[3](3.0 / 8.0, 1.0 / 4.0, 1.0 / 16.0);

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (!insideImage(p, pc.size)) return;
  vec4 pos = imageLoad(position, p);
  vec4 center = imageLoad(src, p);
  if (pos.w <= 0.0 || pc.copyOnly != 0u) {
    imageStore(dst, p, pos.w <= 0.0 ? vec4(0.0) : center);
    return;
  }
  vec3 n = imageLoad(normals, p).xyz;
  // 3x3 Gaussian of the variance (SVGF eq. 5): a steadier std for the luminance weight.
  float gv = 0.0, gw = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if (!insideImage(q, pc.size) || imageLoad(position, q).w <= 0.0) continue;
      float k = (dx == 0 ? 0.5 : 0.25) * (dy == 0 ? 0.5 : 0.25);
      gv += k * imageLoad(src, q).a;
      gw += k;
    }
  }
  float varP = max(gv / gw, 0.0);
  float sdp = sqrt(varP);
  float lp = luminance(center.rgb);
  // Converged: keep it sharp. Not for an empty pixel (lp = 0): it must still gather from noisy
  // neighbours, or the energy they spread would have nowhere to go (see the symmetric w_l).
  if (lp > 0.0 && sdp <= pc.skipRelativeStd * lp) {
    imageStore(dst, p, center);
    return;
  }
  // Taps come in mirrored pairs q = p + d, q' = p - d sharing the weight min(w_q, w_q'): a ramp
  // (the flank of a focus line) loses both sides of a rejected pair, not only the bright one, so
  // the filter stays exact on locally linear signals instead of sliding toward the dim side.
  vec3 sum = kB3[0] * kB3[0] * center.rgb;
  float wsum = kB3[0] * kB3[0], vsum = wsum * wsum * center.a;
  int step = int(pc.stepSize);
  for (int k = 0; k < 12; ++k) {  // the 12 taps of the upper half (dy < 0, or dy = 0 and dx < 0)
    ivec2 d = ivec2(k % 5 - 2, k / 5 - 2);
    if (k >= 10) d = ivec2(k - 12, 0);
    float w = 1e30;  // min over the pair of the edge-stopping weights
    vec4 c2[2];
    for (int side = 0; side < 2 && w > 0.0; ++side) {
      ivec2 q = p + (side == 0 ? d : -d) * step;
      vec4 qpos = insideImage(q, pc.size) ? imageLoad(position, q) : vec4(0.0);
      if (qpos.w <= 0.0) {  // outside or background: the pair is dropped
        w = 0.0;
        break;
      }
      c2[side] = imageLoad(src, q);
      vec3 qn = imageLoad(normals, q).xyz;
      float wPlane = exp(-abs(dot(n, qpos.xyz - pos.xyz)) / (pc.sigmaPlane * pos.w));
      float wNormal = pow(max(dot(n, qn), 0.0), pc.sigmaNormal);
      // Symmetric in p and q (the larger of the two variances): a gather filter moves energy
      // only between pixels that accept each other, so a bright noisy sample that takes in its
      // dark neighbours is also taken in by them (an asymmetric weight, the centre's std alone,
      // let bright pixels dilute into dark ones that refused them: 61 % of a first frame's
      // caustic energy lost on glass_sphere).
      float sdpq = sqrt(max(varP, c2[side].a));
      float wLum = exp(-abs(luminance(c2[side].rgb) - lp) / (pc.sigmaLuminance * sdpq + 1e-10));
      w = min(w, wPlane * wNormal * wLum);
    }
    w *= kB3[abs(d.x)] * kB3[abs(d.y)];
    if (w <= 0.0) continue;
    sum += w * (c2[0].rgb + c2[1].rgb);
    vsum += w * w * (c2[0].a + c2[1].a);
    wsum += 2.0 * w;
  }
  // wsum >= h0^2 > 0 (the centre tap).
  imageStore(dst, p, vec4(sum / wsum, vsum / (wsum * wsum)));
}
