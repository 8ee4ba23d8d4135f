// caustics-scenegen: writes the generated test scenes as glTF 2.0 (.gltf + .bin).
//   caustics-scenegen --out DIR [--scene NAME|all] [--atrium-triangles N] [--atrium-lights K]
//                     [--atrium-culled-lights C]
// Each scene lands in DIR/<name>/<name>.gltf; `--out scenes` regenerates the checked-in files.
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caustics/scenes/scenes.h"

int main(int argc, char** argv) {
  namespace cs = caustics::scenes;
  CLI::App app{"Writes the caustics test scenes as glTF 2.0 (.gltf + one .bin per scene)."};
  std::string outDir;
  std::string sceneName = "all";
  cs::GeneratorOptions options;
  app.add_option("--out", outDir, "Output folder; each scene goes to OUT/<name>/<name>.gltf")
      ->required();
  std::string known = "all";
  for (std::string_view n : cs::sceneNames())
    known += ", " + std::string(n);
  app.add_option("--scene", sceneName, "Scene to write: " + known)->capture_default_str();
  app.add_option("--atrium-triangles", options.atriumTriangles,
                 "Lower bound on the atrium's triangle count (scales its tessellation)")
      ->capture_default_str();
  app.add_option("--atrium-lights", options.atriumLights,
                 "Total atrium lights: 4 fixed ones plus extra point lights in the aisles")
      ->capture_default_str();
  app.add_option("--atrium-culled-lights", options.atriumCulledLights,
                 "Extra atrium point lights inside the closed side room (the baker culls them)")
      ->capture_default_str();
  app.add_option("--glass-sphere-area-light", options.glassSphereAreaLight,
                 "glass_sphere's point light as an emissive disc of this radius (m; 0: the point "
                 "light): a benchmark variant")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    cs::validateOptions(options);
    std::vector<std::string> names;
    if (sceneName == "all") {
      for (std::string_view n : cs::sceneNames())
        names.emplace_back(n);
    } else {
      names.push_back(sceneName);
    }
    // Generate everything before writing anything, so a bad name writes nothing.
    std::vector<cs::GeneratedScene> scenes;
    for (const std::string& name : names)
      scenes.push_back(cs::generateScene(name, options));
    for (const cs::GeneratedScene& scene : scenes) {
      const auto path = cs::writeScene(scene, outDir);
      std::cout << path.string() << ": " << scene.stats.triangles << " triangles, "
                << scene.stats.vertices << " vertices, " << scene.stats.lights << " lights, "
                << scene.stats.cameras << " cameras\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "caustics-scenegen: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
