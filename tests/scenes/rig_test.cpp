// scenes/rigs/*.rig.json: valid JSON, version 1, only the rig format's keys with the right types
// (the importer rejects unknown keys), one rig per shared asset.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kRigs = fs::path(CAUSTICS_SOURCE_DIR) / "scenes" / "rigs";
const fs::path kAssets = "/work/shared/assets";

// The assets in /work/shared/assets (LightsPunctualLamp brings its own lights).
const std::set<std::string> kExpectedRigs = {"AttenuationTest",
                                             "LightsPunctualLamp",
                                             "MetalRoughSpheresNoTextures",
                                             "SponzaLOD4-GeometryOnly",
                                             "ToyCar",
                                             "TransmissionRoughnessTest",
                                             "TransmissionTest"};

void expectKeys(const json& obj, const std::set<std::string>& allowed, const std::string& where) {
  ASSERT_TRUE(obj.is_object()) << where;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    EXPECT_TRUE(allowed.count(it.key())) << where << ": unknown key '" << it.key() << "'";
  }
}

void expectVec3(const json& obj, const char* key, const std::string& where, double lo = -INFINITY,
                double hi = INFINITY) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  ASSERT_TRUE(v.is_array() && v.size() == 3) << where << "." << key;
  for (const json& c : v) {
    ASSERT_TRUE(c.is_number()) << where << "." << key;
    EXPECT_TRUE(std::isfinite(c.get<double>()));
    EXPECT_GE(c.get<double>(), lo) << where << "." << key;
    EXPECT_LE(c.get<double>(), hi) << where << "." << key;
  }
}

double number(const json& obj, const char* key, double fallback) {
  return obj.contains(key) ? obj[key].get<double>() : fallback;
}

json loadRig(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);  // throws on malformed JSON: the test fails naming the file
}

TEST(Rigs, OneRigPerSharedAsset) {
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(kRigs)) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = ".rig.json";
    ASSERT_TRUE(file.size() > suffix.size() && file.ends_with(suffix)) << file;
    found.insert(file.substr(0, file.size() - suffix.size()));
  }
  EXPECT_EQ(found, kExpectedRigs);
}

TEST(Rigs, AssetsWithoutRigsAreCovered) {
  if (!fs::exists(kAssets)) GTEST_SKIP() << kAssets << " is not present on this machine";
  for (const auto& entry : fs::directory_iterator(kAssets)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(fs::exists(kRigs / (name + ".rig.json"))) << "no rig for asset " << name;
  }
}

TEST(Rigs, EveryRigFollowsTheFormat) {
  for (const std::string& name : kExpectedRigs) {
    SCOPED_TRACE(name);
    json rig;
    ASSERT_NO_THROW(rig = loadRig(kRigs / (name + ".rig.json")));
    expectKeys(rig, {"version", "units", "replaceLights", "lights", "camera", "ground"}, "rig");
    ASSERT_TRUE(rig.contains("version"));
    ASSERT_TRUE(rig["version"].is_number_integer());
    EXPECT_EQ(rig["version"].get<int>(), 1);
    if (rig.contains("units")) {
      const std::string units = rig["units"].get<std::string>();
      EXPECT_TRUE(units == "world" || units == "bounds") << units;
    }
    std::set<std::string> lightNames;
    for (const json& l : rig.value("lights", json::array())) {
      expectKeys(l,
                 {"name", "type", "color", "intensity", "range", "position", "direction", "target",
                  "innerConeAngle", "outerConeAngle"},
                 "light");
      ASSERT_TRUE(l.contains("name") && l.contains("type"));
      EXPECT_TRUE(lightNames.insert(l["name"].get<std::string>()).second);
      const std::string type = l["type"].get<std::string>();
      ASSERT_TRUE(type == "point" || type == "spot" || type == "directional") << type;
      expectVec3(l, "color", "light", 0.0, 1.0);
      expectVec3(l, "position", "light");
      expectVec3(l, "direction", "light");
      expectVec3(l, "target", "light");
      EXPECT_GT(number(l, "intensity", 1.0), 0.0);
      EXPECT_FALSE(l.contains("direction") && l.contains("target"));
      if (type != "directional") {
        EXPECT_TRUE(l.contains("position")) << "a new point or spot light needs a position";
      }
      if (type != "point") {
        EXPECT_TRUE(l.contains("direction") || l.contains("target"));
      }
      if (type == "spot") {
        EXPECT_LT(number(l, "innerConeAngle", 0.0), number(l, "outerConeAngle", M_PI / 4.0));
      }
    }
    // LightsPunctualLamp brings its own lights; every other asset needs the rig's.
    if (name == "LightsPunctualLamp") {
      EXPECT_TRUE(lightNames.empty());
      EXPECT_FALSE(rig.value("replaceLights", false));
    } else {
      EXPECT_FALSE(lightNames.empty());
    }
    ASSERT_TRUE(rig.contains("camera")) << "every rig frames its model";
    const json& c = rig["camera"];
    expectKeys(c, {"name", "position", "target", "up", "yfov", "znear", "zfar"}, "camera");
    ASSERT_TRUE(c.contains("position") && c.contains("target"));
    expectVec3(c, "position", "camera");
    expectVec3(c, "target", "camera");
    expectVec3(c, "up", "camera");
    const double yfov = number(c, "yfov", 0.7);
    EXPECT_GT(yfov, 0.0);
    EXPECT_LT(yfov, M_PI);
    const double znear = number(c, "znear", 0.01);
    const double zfar = number(c, "zfar", 0.0);
    EXPECT_GT(znear, 0.0);
    EXPECT_TRUE(zfar == 0.0 || zfar > znear);
    if (rig.contains("ground")) {
      const json& g = rig["ground"];
      expectKeys(g, {"enabled", "offset", "size", "baseColor", "roughness"}, "ground");
      expectVec3(g, "baseColor", "ground", 0.0, 1.0);
      EXPECT_GT(number(g, "size", 4.0), 0.0);
      const double roughness = number(g, "roughness", 1.0);
      EXPECT_GE(roughness, 0.0);
      EXPECT_LE(roughness, 1.0);
    }
  }
}

}  // namespace
