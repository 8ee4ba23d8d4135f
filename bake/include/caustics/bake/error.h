// Bake errors: one message that names the file and the object that failed, e.g.
//   "scenes/box.gltf: accessor 3 (mesh 'Box', primitive 0, POSITION): element 7 is NaN".
// The CLI prints what() and exits 1; nothing is written when a BakeError escapes.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace caustics::bake {

class BakeError : public std::runtime_error {
 public:
  BakeError(const std::filesystem::path& file, const std::string& object, const std::string& what)
      : std::runtime_error(file.string() + ": " + (object.empty() ? "" : object + ": ") + what) {}
};

}  // namespace caustics::bake
