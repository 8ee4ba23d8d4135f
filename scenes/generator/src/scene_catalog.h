// Internal: one builder per scene, and the materials several scenes share.
#pragma once

#include "caustics/scenes/gltf_builder.h"
#include "caustics/scenes/scenes.h"

namespace caustics::scenes::detail {

GeneratedScene buildGlassSphere(const GeneratorOptions& options);
GeneratedScene buildGlassSphereMirror();
GeneratedScene buildMetalRing();
GeneratedScene buildCornellBox();
GeneratedScene buildAtrium(const GeneratorOptions& options);
GeneratedScene buildPool();

// Clear glass: transmission 1, IOR 1.5, smooth, a volume (thickness in mesh units) so the baker
// refracts through a solid rather than a thin wall.
Material clearGlass(const std::string& name, double thickness);
// Polished metal: metallic 1, the given roughness and F0 colour (baseColor).
Material polishedMetal(const std::string& name, const glm::dvec3& color, double roughness);
// Lambertian-like dielectric: metallic 0, roughness 1.
Material diffuse(const std::string& name, const glm::dvec3& color);

// Moves the builder's document and stats into a GeneratedScene.
GeneratedScene finishScene(const std::string& name, GltfBuilder&& builder);

}  // namespace caustics::scenes::detail
