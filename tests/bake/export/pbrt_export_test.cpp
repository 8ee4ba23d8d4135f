// caustics-export-pbrt: every shipped scene exports to a pbrt-v4 file that a small tokenizer
// parses; counts, units and the camera round-trip to the glTF's numbers; errors write nothing.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "caustics/bake/pbrt_export.h"

namespace caustics::bake {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// --- A small pbrt-v4 tokenizer/parser: directives, quoted strings, numbers, [ ] lists. ---

struct Param {
  std::string type, name;
  std::vector<double> numbers;
  std::vector<std::string> strings;  // strings and bools
};

struct Directive {
  std::string name;
  std::vector<std::string> args;  // leading quoted strings (type / names)
  std::vector<double> numbers;    // bare numbers (LookAt, Scale) and ConcatTransform's list
  std::vector<Param> params;
  const Param* find(const std::string& pname) const {
    for (const Param& p : params)
      if (p.name == pname) return &p;
    return nullptr;
  }
  // The parameter, or an empty one (a test failure): .at() on it then fails the test too.
  const Param& get(const std::string& pname) const {
    static const Param kMissing;
    if (const Param* p = find(pname)) return *p;
    ADD_FAILURE() << name << ": no parameter " << pname;
    return kMissing;
  }
};

const std::set<std::string> kDirectives = {
    "ColorSpace",      "Film",          "PixelFilter",     "Sampler",         "Integrator",
    "Scale",           "LookAt",        "Camera",          "WorldBegin",      "AttributeBegin",
    "AttributeEnd",    "LightSource",   "AreaLightSource", "Texture",         "MakeNamedMaterial",
    "MakeNamedMedium", "NamedMaterial", "MediumInterface", "ConcatTransform", "Transform",
    "Shape",           "Material",      "Translate",       "Rotate"};

struct Parsed {
  std::vector<Directive> directives;
  std::string error;  // empty: parsed
  std::vector<const Directive*> all(const std::string& name) const {
    std::vector<const Directive*> v;
    for (const Directive& d : directives)
      if (d.name == name) v.push_back(&d);
    return v;
  }
};

Parsed parsePbrt(const std::string& text) {
  Parsed out;
  std::vector<std::string> tokens;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n')
        ++i;
    } else if (c == '"') {
      const size_t end = text.find('"', i + 1);
      if (end == std::string::npos) {
        out.error = "unterminated string";
        return out;
      }
      if (text.substr(i, end - i).find('\n') != std::string::npos) {
        out.error = "newline in string";
        return out;
      }
      tokens.push_back(text.substr(i, end - i + 1));
      i = end + 1;
    } else if (c == '[' || c == ']') {
      tokens.emplace_back(1, c);
      ++i;
    } else {
      size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) &&
             text[j] != '[' && text[j] != ']' && text[j] != '"')
        ++j;
      tokens.push_back(text.substr(i, j - i));
      i = j;
    }
  }
  auto isNumber = [](const std::string& t, double& v) {
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    return !t.empty() && end == t.c_str() + t.size();
  };
  int depth = 0;
  for (size_t i = 0; i < tokens.size();) {
    const std::string& t = tokens[i];
    if (t[0] == '"' || t == "[" || t == "]") {
      out.error = "expected a directive at token " + std::to_string(i) + ": " + t;
      return out;
    }
    double v;
    if (!kDirectives.count(t)) {
      out.error = "unknown directive " + t;
      return out;
    }
    Directive d;
    d.name = t;
    ++i;
    if (d.name == "AttributeBegin") ++depth;
    if (d.name == "AttributeEnd" && --depth < 0) {
      out.error = "AttributeEnd without AttributeBegin";
      return out;
    }
    // Bare numbers or one bracketed list (LookAt, Scale, ConcatTransform).
    while (i < tokens.size() && isNumber(tokens[i], v))
      d.numbers.push_back(v), ++i;
    if (d.name == "ConcatTransform" || d.name == "Transform") {
      if (i >= tokens.size() || tokens[i] != "[") {
        out.error = d.name + " without [";
        return out;
      }
      for (++i; i < tokens.size() && tokens[i] != "]"; ++i) {
        if (!isNumber(tokens[i], v)) {
          out.error = d.name + ": not a number: " + tokens[i];
          return out;
        }
        d.numbers.push_back(v);
      }
      if (i >= tokens.size()) {
        out.error = "unbalanced [";
        return out;
      }
      ++i;
    }
    // Leading strings that are not "type name" parameter declarations.
    while (i < tokens.size() && tokens[i][0] == '"') {
      const std::string s = tokens[i].substr(1, tokens[i].size() - 2);
      const bool decl =
          s.find(' ') != std::string::npos && i + 1 < tokens.size() &&
          (tokens[i + 1] == "[" || tokens[i + 1][0] == '"' || isNumber(tokens[i + 1], v));
      if (decl) break;
      d.args.push_back(s);
      ++i;
    }
    // Parameters: "type name" [ values ] or a single value.
    while (i < tokens.size() && tokens[i][0] == '"') {
      const std::string s = tokens[i].substr(1, tokens[i].size() - 2);
      const size_t sp = s.find(' ');
      if (sp == std::string::npos) {
        out.error = d.name + ": parameter without a type: " + s;
        return out;
      }
      Param p;
      p.type = s.substr(0, sp);
      p.name = s.substr(sp + 1);
      ++i;
      auto value = [&](const std::string& tok) {
        if (tok[0] == '"')
          p.strings.push_back(tok.substr(1, tok.size() - 2));
        else if (isNumber(tok, v))
          p.numbers.push_back(v);
        else if (tok == "true" || tok == "false")
          p.strings.push_back(tok);
        else
          return false;
        return true;
      };
      if (i < tokens.size() && tokens[i] == "[") {
        for (++i; i < tokens.size() && tokens[i] != "]"; ++i)
          if (!value(tokens[i])) {
            out.error = d.name + " " + p.name + ": bad value " + tokens[i];
            return out;
          }
        if (i >= tokens.size()) {
          out.error = "unbalanced [";
          return out;
        }
        ++i;
      } else if (i < tokens.size() && value(tokens[i])) {
        ++i;
      } else {
        out.error = d.name + " " + p.name + ": no value";
        return out;
      }
      d.params.push_back(std::move(p));
    }
    out.directives.push_back(std::move(d));
  }
  if (depth != 0) out.error = "unbalanced AttributeBegin/End";
  return out;
}

std::vector<fs::path> shippedScenes() {
  std::vector<fs::path> v;
  for (const auto& dir : fs::directory_iterator(fs::path(CAUSTICS_SOURCE_DIR) / "scenes"))
    if (dir.is_directory())
      for (const auto& f : fs::directory_iterator(dir.path()))
        if (f.path().extension() == ".gltf") v.push_back(f.path());
  std::sort(v.begin(), v.end());
  return v;
}

fs::path tempDir() {
  const fs::path d =
      fs::temp_directory_path() / ("caustics_export_test_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

PbrtExport exportScene(const fs::path& gltf, const PbrtExportOptions& o = {},
                       const fs::path& out = "out.pbrt") {
  const Scene scene = importGltf(gltf);
  return exportPbrt(scene, o, out, gltfImageFiles(gltf));
}

std::vector<const Directive*> infiniteLights(const Parsed& p) {
  std::vector<const Directive*> v;
  for (const Directive* d : p.all("LightSource"))
    if (d->args.at(0) == "infinite") v.push_back(d);
  return v;
}

// The tokenizer the export tests rely on must itself reject malformed files.
TEST(PbrtTokenizer, RejectsMalformedFiles) {
  EXPECT_EQ(parsePbrt("WorldBegin\nAttributeBegin\nAttributeEnd\n").error, "");
  EXPECT_NE(parsePbrt("Shape \"trianglemesh\" \"integer indices\" [ 0 1 2\n").error, "");
  EXPECT_NE(parsePbrt("AttributeBegin\n").error, "");
  EXPECT_NE(parsePbrt("AttributeEnd\n").error, "");
  EXPECT_NE(parsePbrt("Frobnicate 1 2\n").error, "");
  EXPECT_NE(parsePbrt("Film \"rgb\" \"integer xresolution\n\" [ 1 ]").error, "");
  EXPECT_NE(parsePbrt("Film \"rgb\" \"xresolution\" [ 1 ]").error, "");
  const Parsed p = parsePbrt("LightSource \"point\" \"rgb I\" [ 1 2 3 ] \"point3 from\" [ 0 0 1 ]");
  ASSERT_EQ(p.error, "");
  EXPECT_EQ(p.directives.at(0).args.at(0), "point");
  EXPECT_EQ(p.directives.at(0).get("I").numbers, (std::vector<double>{1, 2, 3}));
}

TEST(PbrtExport, EveryShippedSceneParsesWithTheIrCounts) {
  const auto scenes = shippedScenes();
  ASSERT_GE(scenes.size(), 6u);
  for (const fs::path& gltf : scenes) {
    SCOPED_TRACE(gltf.string());
    const Scene scene = importGltf(gltf);
    const PbrtExport e = exportPbrt(scene, {}, "out.pbrt", gltfImageFiles(gltf));
    const Parsed p = parsePbrt(e.text);
    ASSERT_EQ(p.error, "");
    size_t shapes = 0;
    for (const Instance& inst : scene.instances)
      shapes += scene.meshes[inst.mesh].geometries.size();
    EXPECT_EQ(p.all("Shape").size(), shapes);
    // One per light, and the environment's "infinite" light when it is not black.
    const glm::vec3 sky = scene.environment.color * scene.environment.intensity;
    const size_t environments = std::max({sky.x, sky.y, sky.z}) > 0.0f ? 1 : 0;
    EXPECT_EQ(p.all("LightSource").size(), scene.lights.size() + environments);
    EXPECT_EQ(infiniteLights(p).size(), environments);
    EXPECT_EQ(p.all("WorldBegin").size(), 1u);
    EXPECT_EQ(p.all("Camera").size(), 1u);
    // One top-level named material per IR material (mix parts carry "::").
    std::set<std::string> topLevel, defined;
    for (const Directive* d : p.all("MakeNamedMaterial")) {
      ASSERT_EQ(d->args.size(), 1u);
      EXPECT_TRUE(defined.insert(d->args[0]).second) << "redefined " << d->args[0];
      if (d->args[0].find("::") == std::string::npos) topLevel.insert(d->args[0]);
      // A mix names materials defined before it.
      if (const Param* m = d->find("materials")) {
        for (const std::string& part : m->strings)
          EXPECT_TRUE(defined.count(part)) << part;
      }
    }
    EXPECT_EQ(topLevel.size(), scene.materials.size());
    // Every shape's NamedMaterial is a top-level material; every mesh is consistent.
    for (const Directive* d : p.all("NamedMaterial")) {
      ASSERT_EQ(d->args.size(), 1u);
      EXPECT_TRUE(topLevel.count(d->args[0])) << d->args[0];
    }
    size_t triangles = 0, irTriangles = 0;
    for (const Instance& inst : scene.instances)
      for (const Geometry& g : scene.meshes[inst.mesh].geometries)
        irTriangles += g.indices.size() / 3;
    for (const Directive* d : p.all("Shape")) {
      ASSERT_EQ(d->args.size(), 1u);
      EXPECT_EQ(d->args[0], "trianglemesh");
      const Param* idx = d->find("indices");
      const Param* pos = d->find("P");
      ASSERT_TRUE(idx && pos);
      ASSERT_EQ(idx->numbers.size() % 3, 0u);
      ASSERT_EQ(pos->numbers.size() % 3, 0u);
      for (double i : idx->numbers)
        ASSERT_LT(i, double(pos->numbers.size() / 3));
      triangles += idx->numbers.size() / 3;
      if (const Param* n = d->find("N")) {
        EXPECT_EQ(n->numbers.size(), pos->numbers.size());
      }
      if (const Param* uv = d->find("uv")) {
        EXPECT_EQ(uv->numbers.size() / 2, pos->numbers.size() / 3);
      }
    }
    EXPECT_EQ(triangles, irTriangles);
    for (const Directive* d : p.all("ConcatTransform"))
      EXPECT_EQ(d->numbers.size(), 16u);
  }
}

TEST(PbrtExport, GlassSpherePointLightAndCameraRoundTrip) {
  const fs::path gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  const Parsed p = parsePbrt(exportScene(gltf).text);
  ASSERT_EQ(p.error, "");
  // scenes/README.md: one point light, 10 cd, white, at (0.25, 2, 0): pbrt I = 10 W/sr per channel.
  const auto lights = p.all("LightSource");
  ASSERT_EQ(lights.size(), 1u);
  EXPECT_EQ(lights[0]->args[0], "point");
  const Param* I = lights[0]->find("I");
  ASSERT_TRUE(I && I->type == "rgb");
  ASSERT_EQ(I->numbers.size(), 3u);
  for (double v : I->numbers)
    EXPECT_DOUBLE_EQ(v, 10.0);
  const Param* from = lights[0]->find("from");
  ASSERT_TRUE(from);
  EXPECT_NEAR(from->numbers[0], 0.25, 1e-6);
  EXPECT_NEAR(from->numbers[1], 2.0, 1e-6);
  EXPECT_NEAR(from->numbers[2], 0.0, 1e-6);
  // Camera main at (1.5, 1.1, 1.5) looking at (0, 0.3, 0), yfov 0.7 rad; square image: fov = yfov.
  const auto scale = p.all("Scale");
  ASSERT_EQ(scale.size(), 1u);
  EXPECT_EQ(scale[0]->numbers, (std::vector<double>{-1, 1, 1}));
  const auto lookAt = p.all("LookAt");
  ASSERT_EQ(lookAt.size(), 1u);
  ASSERT_EQ(lookAt[0]->numbers.size(), 9u);
  const auto& n = lookAt[0]->numbers;
  const glm::dvec3 eye(n[0], n[1], n[2]), target(n[3], n[4], n[5]), up(n[6], n[7], n[8]);
  EXPECT_NEAR(glm::distance(eye, glm::dvec3(1.5, 1.1, 1.5)), 0.0, 1e-5);
  const glm::dvec3 want = glm::normalize(glm::dvec3(0, 0.3, 0) - glm::dvec3(1.5, 1.1, 1.5));
  EXPECT_NEAR(glm::dot(glm::normalize(target - eye), want), 1.0, 1e-6);
  EXPECT_NEAR(glm::dot(up, want), 0.0, 1e-5);  // the camera's up is orthogonal to its view
  EXPECT_GT(up.y, 0.0);
  const auto camera = p.all("Camera");
  ASSERT_EQ(camera.size(), 1u);
  EXPECT_NEAR(camera[0]->get("fov").numbers.at(0), 0.7 * 180.0 / kPi, 1e-4);
  // The camera block precedes WorldBegin, the shapes follow it.
  size_t world = 0, cam = 0, firstShape = 0;
  for (size_t i = 0; i < p.directives.size(); ++i) {
    if (p.directives[i].name == "WorldBegin") world = i;
    if (p.directives[i].name == "Camera") cam = i;
    if (p.directives[i].name == "Shape" && firstShape == 0) firstShape = i;
  }
  EXPECT_LT(cam, world);
  EXPECT_LT(world, firstShape);
}

TEST(PbrtExport, PortraitImageGetsTheHorizontalFov) {
  const fs::path gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  PbrtExportOptions o;
  o.width = 300;
  o.height = 600;
  const Parsed p = parsePbrt(exportScene(gltf, o).text);
  ASSERT_EQ(p.error, "");
  const double want = 2.0 * std::atan(std::tan(0.35) * 0.5) * 180.0 / kPi;
  EXPECT_NEAR(p.all("Camera")[0]->get("fov").numbers.at(0), want, 1e-4);
  const Directive* film = p.all("Film")[0];
  EXPECT_EQ(film->get("xresolution").numbers.at(0), 300);
  EXPECT_EQ(film->get("yresolution").numbers.at(0), 600);
}

TEST(PbrtExport, GlassHasEtaAndTintedGlassABeerLambertMedium) {
  {
    const Parsed p = parsePbrt(
        exportScene(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf").text);
    ASSERT_EQ(p.error, "");
    int dielectrics = 0;
    for (const Directive* d : p.all("MakeNamedMaterial"))
      if (d->get("type").strings.at(0) == "dielectric") {
        ++dielectrics;
        EXPECT_DOUBLE_EQ(d->get("eta").numbers.at(0), 1.5);
        EXPECT_DOUBLE_EQ(d->get("roughness").numbers.at(0), 0.0);
      }
    EXPECT_EQ(dielectrics, 1);
    EXPECT_TRUE(p.all("MakeNamedMedium").empty());  // untinted: no absorption
  }
  // atrium's tinted block: attenuation colour (0.35, 0.75, 0.85) at 0.6 m.
  const Parsed p =
      parsePbrt(exportScene(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/atrium/atrium.gltf").text);
  ASSERT_EQ(p.error, "");
  const auto media = p.all("MakeNamedMedium");
  ASSERT_EQ(media.size(), 1u);
  EXPECT_EQ(media[0]->get("type").strings.at(0), "homogeneous");
  const Param* sa = media[0]->find("sigma_a");
  ASSERT_TRUE(sa && sa->numbers.size() == 3);
  const double c[3] = {0.35, 0.75, 0.85};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(sa->numbers[k], -std::log(c[k]) / 0.6, 1e-5);
    // Beer-Lambert round trip: exp(-sigma_a d) = attenuationColor.
    EXPECT_NEAR(std::exp(-sa->numbers[k] * 0.6), c[k], 1e-6);
  }
  for (double v : media[0]->get("sigma_s").numbers)
    EXPECT_EQ(v, 0.0);
  // The medium is inside exactly the block's shapes, vacuum outside.
  const auto interfaces = p.all("MediumInterface");
  ASSERT_GE(interfaces.size(), 1u);
  for (const Directive* d : interfaces) {
    ASSERT_EQ(d->args.size(), 2u);
    EXPECT_EQ(d->args[0], media[0]->args[0]);
    EXPECT_EQ(d->args[1], "");
  }
}

TEST(PbrtExport, SpotAndDistantLightsMatchTheGltf) {
  const Parsed ring = parsePbrt(
      exportScene(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/metal_ring/metal_ring.gltf").text);
  ASSERT_EQ(ring.error, "");
  const Directive* spot = ring.all("LightSource")[0];
  EXPECT_EQ(spot->args[0], "spot");
  for (double v : spot->get("I").numbers)
    EXPECT_DOUBLE_EQ(v, 45.0);
  // Cones 0.15 / 0.25 rad: coneangle = outer, conedeltaangle = outer - inner (degrees).
  EXPECT_NEAR(spot->get("coneangle").numbers.at(0), 0.25 * 180 / kPi, 1e-4);
  EXPECT_NEAR(spot->get("conedeltaangle").numbers.at(0), 0.10 * 180 / kPi, 1e-4);
  // Aimed at the ring's centre from (-2.4, 1.45, 0).
  const auto& f = spot->get("from").numbers;
  const auto& t = spot->get("to").numbers;
  const glm::dvec3 dir = glm::normalize(glm::dvec3(t[0] - f[0], t[1] - f[1], t[2] - f[2]));
  EXPECT_NEAR(f[0], -2.4, 1e-5);
  EXPECT_GT(dir.x, 0.8);
  EXPECT_LT(dir.y, 0.0);
  // The steel: a conductor with F0 reflectance and GGX alpha = 0.02^2.
  bool conductor = false;
  for (const Directive* d : ring.all("MakeNamedMaterial"))
    if (d->get("type").strings.at(0) == "conductor") {
      conductor = true;
      EXPECT_NEAR(d->get("roughness").numbers.at(0), 0.0004, 1e-9);
      EXPECT_EQ(d->get("remaproughness").strings.at(0), "false");
      EXPECT_NEAR(d->get("reflectance").numbers.at(0), 0.95, 1e-6);
    }
  EXPECT_TRUE(conductor);

  const Parsed pool =
      parsePbrt(exportScene(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/pool/pool.gltf").text);
  ASSERT_EQ(pool.error, "");
  const Directive* sun = pool.all("LightSource")[0];
  EXPECT_EQ(sun->args[0], "distant");
  // 3 lux, colour (1, 0.98, 0.95): L = E per channel, travelling along normalize(0.3, -1, 0.2).
  const auto& L = sun->get("L").numbers;
  EXPECT_NEAR(L[0], 3.0, 1e-6);
  EXPECT_NEAR(L[1], 2.94, 1e-5);
  EXPECT_NEAR(L[2], 2.85, 1e-5);
  const auto& to = sun->get("to").numbers;
  const glm::dvec3 travel = glm::normalize(glm::dvec3(to[0], to[1], to[2]));
  EXPECT_NEAR(glm::dot(travel, glm::normalize(glm::dvec3(0.3, -1, 0.2))), 1.0, 1e-6);
}

TEST(PbrtExport, BaseColorTexturesReferenceTheGltfImages) {
  const fs::path gltf = "/work/shared/assets/ToyCar/glTF/ToyCar.gltf";
  if (!fs::exists(gltf)) GTEST_SKIP() << gltf << " not present";
  const fs::path dir = tempDir();
  const Scene scene = importGltf(gltf);
  const Parsed p = parsePbrt(exportPbrt(scene, {}, dir / "car.pbrt", gltfImageFiles(gltf)).text);
  ASSERT_EQ(p.error, "");
  size_t textured = 0;
  for (const Material& m : scene.materials)
    textured += m.params.baseColorImage >= 0 ? 1 : 0;
  const auto textures = p.all("Texture");
  ASSERT_GT(textured, 0u);
  EXPECT_EQ(textures.size(), textured);
  for (const Directive* t : textures) {
    EXPECT_EQ(t->args.at(2), "imagemap");
    // Relative to the output's folder, as pbrt resolves it; the file exists.
    EXPECT_TRUE(fs::exists(dir / t->get("filename").strings.at(0)))
        << t->get("filename").strings.at(0);
    EXPECT_EQ(t->get("encoding").strings.at(0), "sRGB");
  }
  fs::remove_all(dir);
}

TEST(PbrtExport, IsDeterministic) {
  const fs::path gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/cornell_box/cornell_box.gltf";
  EXPECT_EQ(exportScene(gltf).text, exportScene(gltf).text);
}

TEST(PbrtExport, BadOptionsThrowNamingTheFile) {
  const fs::path gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  PbrtExportOptions o;
  o.camera = 7;
  try {
    exportScene(gltf, o);
    FAIL() << "no error";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("glass_sphere.gltf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("camera 7 does not exist"), std::string::npos) << e.what();
  }
  o = {};
  o.width = 0;
  EXPECT_THROW(exportScene(gltf, o), BakeError);
}

// --- The command line: output, errors, no half-written files. ---

int runCli(const std::string& args) {
  const std::string cmd = std::string(CAUSTICS_EXPORT_PBRT_EXE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// --- environment, ambient, area lights, the sun's disc (docs/pbrt-export.md) -------------------

Scene glassSphere() {
  return importGltf(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf");
}

TEST(PbrtExport, ConstantEnvironmentIsAnInfiniteLightAndAmbientOnlyAComment) {
  Scene scene = glassSphere();
  EXPECT_TRUE(infiniteLights(parsePbrt(exportPbrt(scene, {}, "o.pbrt", {}).text)).empty())
      << "no environment by default";
  scene.environment.color = {0.5f, 0.25f, 1.0f};
  scene.environment.intensity = 2.0f;
  scene.environment.ambient = 0.03f;
  const PbrtExport e = exportPbrt(scene, {}, "o.pbrt", {});
  const Parsed p = parsePbrt(e.text);
  ASSERT_EQ(p.error, "");
  const auto inf = infiniteLights(p);
  ASSERT_EQ(inf.size(), 1u);
  const auto& L = inf[0]->get("L").numbers;
  ASSERT_EQ(L.size(), 3u);
  EXPECT_DOUBLE_EQ(L[0], 1.0);
  EXPECT_DOUBLE_EQ(L[1], 0.5);
  EXPECT_DOUBLE_EQ(L[2], 2.0);
  EXPECT_EQ(inf[0]->find("filename"), nullptr);
  EXPECT_NE(e.text.find("# ambient 0.03 is not exported: a non-physical fill"), std::string::npos);
  // A black environment is none.
  scene.environment.color = {0, 0, 0};
  EXPECT_TRUE(infiniteLights(parsePbrt(exportPbrt(scene, {}, "o.pbrt", {}).text)).empty());
}

TEST(PbrtExport, EnvironmentImageNamesItsEqualAreaConversionInOurOrientation) {
  const fs::path dir = tempDir();
  Scene scene = glassSphere();
  scene.environment.color = {1, 1, 1};
  scene.environment.intensity = 3.0f;
  scene.environment.image = dir / "sky" / "noon.hdr";
  const PbrtExport e = exportPbrt(scene, {}, dir / "o.pbrt", {});
  const Parsed p = parsePbrt(e.text);
  ASSERT_EQ(p.error, "");
  const auto inf = infiniteLights(p);
  ASSERT_EQ(inf.size(), 1u);
  EXPECT_EQ(inf[0]->get("filename").strings.at(0), "sky/noon.equiarea.exr");
  EXPECT_DOUBLE_EQ(inf[0]->get("scale").numbers.at(0), 3.0);
  EXPECT_NE(e.text.find("imgtool makeequiarea sky/noon.hdr --outfile sky/noon.equiarea.exr"),
            std::string::npos);
  bool warned = false;
  for (const std::string& w : e.warnings)
    warned = warned || w.find("imgtool makeequiarea") != std::string::npos;
  EXPECT_TRUE(warned);
  // The light's transform: the last ConcatTransform before the infinite light.
  const Directive* transform = nullptr;
  for (const Directive& d : p.directives) {
    if (&d == inf[0]) break;
    if (d.name == "ConcatTransform") transform = &d;
  }
  ASSERT_NE(transform, nullptr);
  ASSERT_EQ(transform->numbers.size(), 16u);
  const glm::dmat3 m(transform->numbers[0], transform->numbers[1], transform->numbers[2],
                     transform->numbers[4], transform->numbers[5], transform->numbers[6],
                     transform->numbers[8], transform->numbers[9], transform->numbers[10]);
  // A world direction's texel in our convention (docs/runtime.md "Environment": +y up,
  // u = 0.5 + atan2(x, -z) / 2 pi, v = acos(y) / pi) is the texel pbrt's equirect convention
  // (z up, u = atan2(y, x) / 2 pi in [0, 1), v = acos(z) / pi) gives its light-space direction.
  for (const glm::dvec3& raw :
       {glm::dvec3(0, 0, -1), glm::dvec3(1, 0, 0), glm::dvec3(0.3, 0.8, 0.2),
        glm::dvec3(-0.5, -0.4, 0.7), glm::dvec3(0.1, 0.2, -0.9)}) {
    const glm::dvec3 d = glm::normalize(raw);
    double u = 0.5 + std::atan2(d.x, -d.z) / (2 * kPi);
    u -= std::floor(u);
    const double v = std::acos(d.y) / kPi;
    const glm::dvec3 l = glm::inverse(m) * d;
    double u2 = std::atan2(l.y, l.x) / (2 * kPi);
    u2 -= std::floor(u2);
    const double v2 = std::acos(std::clamp(l.z, -1.0, 1.0)) / kPi;
    EXPECT_NEAR(std::remainder(u - u2, 1.0), 0.0, 1e-9) << raw.x << " " << raw.y << " " << raw.z;
    EXPECT_NEAR(v, v2, 1e-9);
  }
  fs::remove_all(dir);
}

TEST(PbrtExport, EmissiveMaterialsBecomeDiffuseAreaLightsOnTheirShapes) {
  Scene scene = glassSphere();
  ASSERT_FALSE(scene.materials.empty());
  EXPECT_TRUE(parsePbrt(exportPbrt(scene, {}, "o.pbrt", {}).text).all("AreaLightSource").empty());
  // The first material glows; a second with factor 0 and strength 10 does not.
  scene.materials[0].params.emissive = {0.5f, 0.25f, 1.0f};
  scene.materials[0].params.emissiveStrength = 4.0f;
  scene.materials[0].params.doubleSided = true;
  if (scene.materials.size() > 1) {
    scene.materials[1].params.emissive = {0, 0, 0};
    scene.materials[1].params.emissiveStrength = 10.0f;
  }
  size_t uses = 0;
  for (const Instance& inst : scene.instances)
    for (const Geometry& g : scene.meshes[inst.mesh].geometries)
      uses += g.material == 0 ? 1 : 0;
  ASSERT_GT(uses, 0u);
  const Parsed p = parsePbrt(exportPbrt(scene, {}, "o.pbrt", {}).text);
  ASSERT_EQ(p.error, "");
  const auto areas = p.all("AreaLightSource");
  ASSERT_EQ(areas.size(), uses);
  EXPECT_EQ(areas[0]->args.at(0), "diffuse");
  const auto& L = areas[0]->get("L").numbers;
  EXPECT_DOUBLE_EQ(L.at(0), 2.0);
  EXPECT_DOUBLE_EQ(L.at(1), 1.0);
  EXPECT_DOUBLE_EQ(L.at(2), 4.0);
  EXPECT_EQ(areas[0]->get("twosided").strings.at(0), "true");
  scene.materials[0].params.doubleSided = false;
  const Parsed one = parsePbrt(exportPbrt(scene, {}, "o.pbrt", {}).text);
  EXPECT_EQ(one.all("AreaLightSource").at(0)->get("twosided").strings.at(0), "false");
  // An emissive texture is not exported: the factor's radiance, and a warning saying so.
  scene.materials[0].params.emissiveImage = 0;
  const PbrtExport textured = exportPbrt(scene, {}, "o.pbrt", {});
  bool warned = false;
  for (const std::string& w : textured.warnings)
    warned = warned || w.find("normal and emissive textures are not exported") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(PbrtExport, SunsDiscIsExportedAsADeltaLightWithAComment) {
  Scene scene = importGltf(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/pool/pool.gltf");
  size_t sun = scene.lights.size();
  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type == formats::LightType::Directional) sun = i;
  ASSERT_LT(sun, scene.lights.size());
  scene.lights[sun].angularDiameter = 0.0093f;
  const PbrtExport e = exportPbrt(scene, {}, "o.pbrt", {});
  ASSERT_EQ(parsePbrt(e.text).error, "");
  EXPECT_NE(e.text.find("angularDiameter 0.0093 rad not exported: pbrt-v4's distant light is a "
                        "delta light"),
            std::string::npos);
  bool warned = false;
  for (const std::string& w : e.warnings)
    warned = warned || w.find("angularDiameter 0.0093") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(PbrtExportCli, WritesTheFileAtomically) {
  const fs::path dir = tempDir();
  const fs::path out = dir / "glass.pbrt";
  const std::string gltf =
      std::string(CAUSTICS_SOURCE_DIR) + "/scenes/glass_sphere/glass_sphere.gltf";
  ASSERT_EQ(runCli(gltf + " -o " + out.string() + " --integrator bdpt --spp 4 --max-depth 5"), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const Parsed p = parsePbrt(ss.str());
  ASSERT_EQ(p.error, "");
  const Directive* integrator = p.all("Integrator")[0];
  EXPECT_EQ(integrator->args[0], "bdpt");
  EXPECT_EQ(integrator->get("maxdepth").numbers.at(0), 5);
  EXPECT_EQ(p.all("Sampler")[0]->get("pixelsamples").numbers.at(0), 4);
  EXPECT_EQ(p.all("Film")[0]->get("filename").strings.at(0), "glass.exr");
  // Only the output in the folder: the temporary was renamed away.
  size_t files = 0;
  for (const auto& f : fs::directory_iterator(dir))
    ++files, (void)f;
  EXPECT_EQ(files, 1u);
  fs::remove_all(dir);
}

TEST(PbrtExportCli, BadInputFailsWithNoOutput) {
  const fs::path dir = tempDir();
  const fs::path out = dir / "x.pbrt";
  const std::string gltf =
      std::string(CAUSTICS_SOURCE_DIR) + "/scenes/glass_sphere/glass_sphere.gltf";
  EXPECT_EQ(runCli((dir / "missing.gltf").string() + " -o " + out.string()), 1);
  {
    std::ofstream bad(dir / "bad.gltf");
    bad << "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": 3 ";
  }
  EXPECT_EQ(runCli((dir / "bad.gltf").string() + " -o " + out.string()), 1);
  EXPECT_EQ(runCli(gltf + " -o " + out.string() + " --camera 5"), 1);
  EXPECT_EQ(runCli(gltf + " -o " + out.string() + " --width 0"), 2);
  EXPECT_EQ(runCli(gltf + " -o " + out.string() + " --integrator path"), 2);
  EXPECT_EQ(runCli(gltf + " -o " + (dir / "no_such_dir" / "x.pbrt").string()), 1);
  EXPECT_FALSE(fs::exists(out));
  // Nothing but the bad glTF was left behind (no temporaries).
  size_t files = 0;
  for (const auto& f : fs::directory_iterator(dir))
    ++files, (void)f;
  EXPECT_EQ(files, 1u);
  // A failed export does not clobber an existing file.
  {
    std::ofstream keep(out);
    keep << "old";
  }
  EXPECT_EQ(runCli(gltf + " -o " + out.string() + " --camera 5"), 1);
  std::ifstream in(out);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "old");
  fs::remove_all(dir);
}

TEST(PbrtExportCli, RigCameraAndLightAreExported) {
  // A rig replacing the lights and the camera of glass_sphere.
  const fs::path dir = tempDir();
  const fs::path rig = dir / "r.rig.json";
  {
    std::ofstream r(rig);
    r << R"({"version": 1, "replaceLights": true,
             "lights": [{"name": "k", "type": "point", "intensity": 7.5, "color": [1, 0.5, 0.25],
                         "position": [0, 3, 0]}],
             "camera": {"position": [0, 1, 3], "target": [0, 0.5, 0], "yfov": 0.6}})";
  }
  Scene scene = importGltf(fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf");
  applyRig(scene, rig);
  const Parsed p = parsePbrt(exportPbrt(scene, {}, dir / "o.pbrt", {}).text);
  ASSERT_EQ(p.error, "");
  const auto lights = p.all("LightSource");
  ASSERT_EQ(lights.size(), 1u);
  const auto& I = lights[0]->get("I").numbers;
  EXPECT_NEAR(I[0], 7.5, 1e-6);
  EXPECT_NEAR(I[1], 3.75, 1e-6);
  EXPECT_NEAR(I[2], 1.875, 1e-6);
  const auto& n = p.all("LookAt")[0]->numbers;
  EXPECT_NEAR(n[0], 0.0, 1e-6);
  EXPECT_NEAR(n[1], 1.0, 1e-6);
  EXPECT_NEAR(n[2], 3.0, 1e-6);
  EXPECT_NEAR(p.all("Camera")[0]->get("fov").numbers.at(0), 0.6 * 180 / kPi, 1e-4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace caustics::bake
