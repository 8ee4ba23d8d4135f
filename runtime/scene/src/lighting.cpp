// The scene's light tables on the CPU (docs/runtime.md, "Light"): area-light emitters and the
// environment's sampling distribution. Tested without a GPU (tests/runtime/lighting_test.cpp).
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/scene/gpu_scene.h"
#include "shared/optics.h"

namespace caustics::scene {

EmitterTable buildEmitters(const formats::Package& p, const EmissionTexel& texel) {
  EmitterTable t;
  t.firstEmitter.assign(p.lights.size(), 0);
  t.emitterCount.assign(p.lights.size(), 0);
  t.weightedArea.assign(p.lights.size(), 0.0f);
  std::vector<double> power;  // per emitter, luminance W
  for (size_t li = 0; li < p.lights.size(); ++li) {
    const formats::LightRecord& l = p.lights[li];
    t.firstEmitter[li] = static_cast<uint32_t>(t.emitters.size());
    if (l.type != formats::LightType::Area) continue;
    const std::string what = "light " + std::to_string(li) + " ('" + l.name + "')";
    if (l.emitterInstance >= p.instances.size())
      throw std::runtime_error(what + ": emitter instance " + std::to_string(l.emitterInstance) +
                               " out of range");
    const formats::InstanceRecord& inst = p.instances[l.emitterInstance];
    if (inst.mesh >= p.meshes.size() || l.emitterGeometry >= p.meshes[inst.mesh].geometries.size())
      throw std::runtime_error(what + ": emitter geometry " + std::to_string(l.emitterGeometry) +
                               " out of range");
    const formats::GeometryRecord& g = p.meshes[inst.mesh].geometries[l.emitterGeometry];
    if (size_t(g.firstIndex) + g.indexCount > p.indices.size())
      throw std::runtime_error(what + ": emitter indices out of range");
    const glm::mat4 m = glm::make_mat4(inst.transform.data());
    // glTF 2.0 §3.7.2.1: a negative determinant flips the winding, so the front face's normal
    // is sign(det) * cross(e1, e2) in world space.
    const float side = glm::determinant(glm::mat3(m)) < 0.0f ? -1.0f : 1.0f;
    const glm::vec3 radiance = glm::vec3(l.color[0], l.color[1], l.color[2]) * l.intensity;
    const double sides = l.twoSided ? 2.0 : 1.0;
    double lightArea = 0.0;
    const size_t first = t.emitters.size();
    std::vector<double> areaRun;
    const bool textured = texel && g.material < p.materials.size() &&
                          p.materials[g.material].params.emissiveImage >= 0;
    for (uint32_t k = 0; k + 2 < g.indexCount; k += 3) {
      glm::vec3 v[3];
      glm::vec2 uv[3];
      for (int c = 0; c < 3; ++c) {
        const uint32_t vi = g.firstVertex + p.indices[g.firstIndex + k + uint32_t(c)];
        if (vi >= p.vertices.size())
          throw std::runtime_error(what + ": emitter vertex " + std::to_string(vi) +
                                   " out of range");
        const auto& pos = p.vertices[vi].position;
        v[c] = glm::vec3(m * glm::vec4(pos[0], pos[1], pos[2], 1.0f));
        uv[c] = {p.vertices[vi].uv[0], p.vertices[vi].uv[1]};
      }
      shader::GpuEmitter e{};
      e.p0 = v[0];
      e.e1 = v[1] - v[0];
      e.e2 = v[2] - v[0];
      const glm::vec3 c = glm::cross(e.e1, e.e2);
      const float len = glm::length(c);
      if (!(len > 0.0f) || !std::isfinite(len)) continue;  // degenerate: emits nothing
      e.normal = side * c / len;
      e.area = 0.5f * len;
      e.light = static_cast<uint32_t>(li);
      // The emissive texture's mean over the triangle: 16 stratified barycentric points.
      e.scale = glm::vec3(1.0f);
      if (textured) {
        glm::vec3 sum(0.0f);
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < 4; ++b) {
            const glm::vec2 bary =
                shader::sampleTriangleBarycentric((a + 0.5f) / 4.0f, (b + 0.5f) / 4.0f);
            const glm::vec2 at = uv[0] + bary.x * (uv[1] - uv[0]) + bary.y * (uv[2] - uv[0]);
            sum += texel(g.material, at);
          }
        }
        e.scale = sum / 16.0f;
      }
      e.scaleLuminance = shader::luminance709(e.scale);
      lightArea += double(e.area) * double(e.scaleLuminance);
      areaRun.push_back(lightArea);
      t.emitters.push_back(e);
      // Emitted power of a Lambertian emitter: pi L A per side (pbrt-v4 §12.2).
      power.push_back(double(CAUSTICS_PI) * double(shader::luminance709(radiance * e.scale)) *
                      double(e.area) * sides);
    }
    for (size_t i = first; i < t.emitters.size(); ++i)
      t.emitters[i].lightCdf = lightArea > 0.0 ? float(areaRun[i - first] / lightArea) : 1.0f;
    if (t.emitters.size() > first) t.emitters.back().lightCdf = 1.0f;
    t.emitterCount[li] = static_cast<uint32_t>(t.emitters.size() - first);
    t.weightedArea[li] = float(lightArea);
  }
  double total = 0.0;
  for (double w : power)
    total += w;
  double run = 0.0;
  for (size_t i = 0; i < t.emitters.size(); ++i) {
    run += power[i];
    t.emitters[i].cdf = total > 0.0 ? float(run / total) : 0.0f;
  }
  if (total > 0.0 && !t.emitters.empty()) t.emitters.back().cdf = 1.0f;
  t.totalPower = float(total);
  return t;
}

EnvironmentTables buildEnvironmentTables(uint32_t width, uint32_t height,
                                         const std::vector<float>& rgb) {
  if (width == 0 || height == 0 || rgb.size() != size_t(width) * height * 3)
    throw std::invalid_argument("environment tables: " + std::to_string(width) + "x" +
                                std::to_string(height) + " with " + std::to_string(rgb.size()) +
                                " floats");
  EnvironmentTables t;
  const uint32_t w = width, h = height;
  t.tables.assign(size_t(h + 1) + size_t(h) * (w + 1), 0.0f);
  std::vector<double> rowIntegral(h, 0.0);
  for (uint32_t y = 0; y < h; ++y) {
    // f = luminance * sin(theta) at the row's centre: the (u, v) density of a uniform sphere
    // sample is proportional to sin(theta) (dOmega = 2 pi^2 sin(theta) du dv).
    const double sinTheta = std::sin(double(CAUSTICS_PI) * (double(y) + 0.5) / h);
    const size_t row = size_t(h + 1) + size_t(y) * (w + 1);
    double run = 0.0;
    std::vector<double> cdf(w + 1, 0.0);
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = (size_t(y) * w + x) * 3;
      const double f =
          double(shader::luminance709(glm::vec3(rgb[i], rgb[i + 1], rgb[i + 2]))) * sinTheta;
      run += std::max(f, 0.0) / w;
      cdf[x + 1] = run;
    }
    rowIntegral[y] = run;
    for (uint32_t x = 0; x <= w; ++x) {
      // A black row: uniform (never chosen by the marginal, but well defined).
      t.tables[row + x] = run > 0.0 ? float(cdf[x] / run) : float(double(x) / w);
    }
    t.tables[row + w] = 1.0f;
  }
  double run = 0.0;
  for (uint32_t y = 0; y < h; ++y) {
    run += rowIntegral[y] / h;
    t.tables[y + 1] = float(run);
  }
  t.integral = float(run);
  for (uint32_t y = 0; y <= h; ++y)
    t.tables[y] = run > 0.0 ? float(double(t.tables[y]) / run) : float(double(y) / h);
  t.tables[h] = 1.0f;
  return t;
}

namespace {

float parseLevel(const std::string& item, const char* option) {
  try {
    size_t used = 0;
    const float v = std::stof(item, &used);
    if (used != item.size()) throw std::invalid_argument(item);
    if (!std::isfinite(v) || v < 0.0f) throw std::out_of_range(item);
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(std::string(option) + ": '" + item +
                                "' is not a finite number >= 0");
  }
}

}  // namespace

void applyLightOverrides(formats::EnvironmentRecord& env, const LightOverrides& o) {
  if (o.environment) {
    const std::string& v = *o.environment;
    if (v.empty()) throw std::invalid_argument("--environment: empty value");
    const std::string ext = std::filesystem::path(v).extension().string();
    if (v == "none") {
      env = formats::EnvironmentRecord{formats::Vec3{0, 0, 0}, 1.0f, "", env.ambient};
    } else if (ext == ".exr" || ext == ".hdr" || ext == ".EXR" || ext == ".HDR") {
      const std::filesystem::path path = std::filesystem::absolute(v);
      if (!std::filesystem::exists(path))
        throw std::runtime_error(v + ": --environment image not found");
      env.color = {1, 1, 1};
      env.intensity = 1.0f;
      env.image = path.string();
    } else {
      std::vector<float> c;
      std::stringstream in(v);
      std::string item;
      while (std::getline(in, item, ','))
        c.push_back(parseLevel(item, "--environment"));
      if (c.size() != 1 && c.size() != 3) {
        throw std::invalid_argument("--environment: '" + v +
                                    "' is neither a number, R,G,B, none nor an .exr/.hdr file");
      }
      env.color = c.size() == 1 ? formats::Vec3{c[0], c[0], c[0]} : formats::Vec3{c[0], c[1], c[2]};
      env.intensity = 1.0f;
      env.image.clear();
    }
  }
  if (o.environmentIntensity) {
    if (!std::isfinite(*o.environmentIntensity) || *o.environmentIntensity < 0.0f)
      throw std::invalid_argument("--environment-intensity must be a finite number >= 0");
    env.intensity = *o.environmentIntensity;
  }
  if (o.ambient) {
    if (!std::isfinite(*o.ambient) || *o.ambient < 0.0f)
      throw std::invalid_argument("--ambient must be a finite number >= 0");
    env.ambient = *o.ambient;
  }
}

}  // namespace caustics::scene
