#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "caustics/bake/baker.h"
#include "caustics/formats/package_io.h"

namespace caustics::test {
namespace {

struct Quad {
  glm::vec3 corner, edgeU, edgeV;  // counter-clockwise seen from the normal side
  int material;
};

}  // namespace

std::filesystem::path freshTempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("caustics_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path writeAnalyticScene(const std::filesystem::path& dir) {
  const float f = kFloorHalf;
  // cross(edgeU, edgeV) is the normal.
  const Quad quads[] = {
      {{-f, 0, f}, {2 * f, 0, 0}, {0, 0, -2 * f}, 0},            // floor, +y
      {{1.0f, 1.0f, 0.3f}, {0.6f, 0, 0}, {0, 0, -0.6f}, 1},      // occluder, +y
      {{-2.0f, 0.0f, kMirrorZ}, {4.0f, 0, 0}, {0, 2.0f, 0}, 2},  // mirror, +z
  };
  std::vector<uint8_t> bin;
  auto append = [&](const void* data, size_t bytes) {
    const size_t at = bin.size();
    bin.resize(at + bytes);
    std::memcpy(bin.data() + at, data, bytes);
    return at;
  };
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["extensionsUsed"] = {"KHR_lights_punctual"};
  j["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"name", "key"}, {"type", "point"}, {"color", {1, 1, 1}}, {"intensity", kLightIntensity}}};
  j["materials"] = {
      {{"name", "floor"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {kFloorAlbedo, kFloorAlbedo, kFloorAlbedo, 1}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 1.0}}},
       {"doubleSided", true}},
      {{"name", "occluder"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0.5, 0.5, 0.5, 1}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 1.0}}},
       {"doubleSided", true}},
      {{"name", "mirror"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}}};
  nlohmann::json nodes = nlohmann::json::array();
  nlohmann::json meshes = nlohmann::json::array();
  nlohmann::json accessors = nlohmann::json::array();
  nlohmann::json views = nlohmann::json::array();
  const char* names[] = {"floor", "occluder", "mirror"};
  for (int q = 0; q < 3; ++q) {
    const Quad& s = quads[q];
    const glm::vec3 n = glm::normalize(glm::cross(s.edgeU, s.edgeV));
    // A 4x4 grid of quads per surface (small triangles interpolate better than 2 huge ones).
    const int k = 4;
    std::vector<float> pos, nrm, uv;
    std::vector<uint32_t> idx;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (int b = 0; b <= k; ++b) {
      for (int a = 0; a <= k; ++a) {
        const glm::vec3 p = s.corner + s.edgeU * (float(a) / k) + s.edgeV * (float(b) / k);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        pos.insert(pos.end(), {p.x, p.y, p.z});
        nrm.insert(nrm.end(), {n.x, n.y, n.z});
        uv.insert(uv.end(), {float(a) / k, float(b) / k});
      }
    }
    for (int b = 0; b < k; ++b) {
      for (int a = 0; a < k; ++a) {
        const uint32_t i0 = uint32_t(b * (k + 1) + a), i1 = i0 + 1, i2 = i0 + uint32_t(k + 1),
                       i3 = i2 + 1;
        idx.insert(idx.end(), {i0, i1, i3, i0, i3, i2});
      }
    }
    const size_t firstAccessor = accessors.size();
    auto view = [&](const void* data, size_t bytes, int target) {
      while (bin.size() % 4)
        bin.push_back(0);
      const size_t at = append(data, bytes);
      views.push_back(
          {{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes}, {"target", target}});
      return views.size() - 1;
    };
    const size_t count = pos.size() / 3;
    accessors.push_back({{"bufferView", view(pos.data(), pos.size() * 4, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"},
                         {"min", {lo.x, lo.y, lo.z}},
                         {"max", {hi.x, hi.y, hi.z}}});
    accessors.push_back({{"bufferView", view(nrm.data(), nrm.size() * 4, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"}});
    accessors.push_back({{"bufferView", view(uv.data(), uv.size() * 4, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC2"}});
    accessors.push_back({{"bufferView", view(idx.data(), idx.size() * 4, 34963)},
                         {"componentType", 5125},
                         {"count", idx.size()},
                         {"type", "SCALAR"}});
    meshes.push_back({{"name", names[q]},
                      {"primitives",
                       {{{"attributes",
                          {{"POSITION", firstAccessor},
                           {"NORMAL", firstAccessor + 1},
                           {"TEXCOORD_0", firstAccessor + 2}}},
                         {"indices", firstAccessor + 3},
                         {"material", s.material}}}}});
    nodes.push_back({{"name", names[q]}, {"mesh", q}});
  }
  nodes.push_back({{"name", "key"},
                   {"translation", {kLightPos.x, kLightPos.y, kLightPos.z}},
                   {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  j["nodes"] = nodes;
  j["scenes"] = {{{"nodes", {0, 1, 2, 3}}}};
  j["meshes"] = meshes;
  j["accessors"] = accessors;
  j["bufferViews"] = views;
  j["buffers"] = {{{"uri", "analytic.bin"}, {"byteLength", bin.size()}}};
  std::ofstream(dir / "analytic.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  std::ofstream(dir / "analytic.gltf") << j.dump(1);
  return dir / "analytic.gltf";
}

void bakePackage(const std::filesystem::path& gltf, const std::filesystem::path& package) {
  bake::BakeOptions options;
  options.input = gltf;
  formats::writePackage(bake::bakeScene(options).package, package);
}

image::Image expectBitIdenticalExrLayers(const std::filesystem::path& a,
                                         const std::filesystem::path& b) {
  image::Image ia = image::readExr(a);
  const image::Image ib = image::readExr(b);
  for (const char* name : {"", "direct", "caustics_illumination", "caustics_mixed", "observation",
                           "depth", "normal"}) {
    const image::Layer* la = ia.find(name);
    const image::Layer* lb = ib.find(name);
    EXPECT_TRUE(la && lb) << "layer '" << name << "' missing";
    if (!la || !lb) continue;
    EXPECT_EQ(la->pixels.size(), lb->pixels.size()) << "layer '" << name << "'";
    if (la->pixels.size() != lb->pixels.size()) continue;
    EXPECT_EQ(std::memcmp(la->pixels.data(), lb->pixels.data(), la->pixels.size() * sizeof(float)),
              0)
        << "layer '" << name << "' differs bitwise between runs";
    size_t nonFinite = 0;
    for (float v : la->pixels)
      nonFinite += std::isfinite(v) ? 0 : 1;
    EXPECT_EQ(nonFinite, 0u) << "layer '" << name << "'";
  }
  return ia;
}

int runRender(const std::string& args, std::string* output) {
  const std::string cmd = std::string(CAUSTICS_RENDER_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[512];
  std::string out;
  while (fgets(buf, sizeof buf, pipe))
    out += buf;
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace caustics::test
