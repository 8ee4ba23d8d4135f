// --environment, --environment-intensity, --ambient: the render-time light overrides of
// caustics-render, caustics-bench and caustics-viewer (scene::LightOverrides; docs/runtime.md,
// "Light"). One definition of their names and help.
#pragma once

#include <CLI/CLI.hpp>

#include "caustics/scene/gpu_scene.h"

namespace caustics::apps {

inline void addLightOptions(CLI::App& app, scene::LightOverrides& light) {
  app.add_option("--environment", light.environment,
                 "environment light, overriding the package's: none, a grey radiance G, R,G,B, "
                 "or an equirectangular .exr/.hdr map (W/(sr m^2); docs/runtime.md)");
  app.add_option("--environment-intensity", light.environmentIntensity,
                 "scale of the environment's radiance (overrides the package's)");
  app.add_option("--ambient", light.ambient,
                 "NON-physical fill: ambient * albedo on every diffuse surface (default: the "
                 "package's, 0 unless the rig or glTF sets it)");
}

}  // namespace caustics::apps
