// Material classification: diffuse / specular / mixed (docs/materials.md has the thresholds).
#pragma once

#include "caustics/bake/scene.h"

namespace caustics::bake {

struct ClassifyThresholds {
  // A lobe counts as specular (delta or near-delta) when roughness <= this.
  float specularRoughness = 0.1f;
  // metallic >= this: a conductor, no diffuse part.
  float metal = 0.9f;
  // transmission >= this: a dielectric whose diffuse part is gone.
  float transmission = 0.9f;
  // The diffuse part is negligible below this weight (1 - metallic)(1 - transmission).
  float diffuseWeight = 0.1f;
};

// Decides formats::MaterialClass and the reason bits for one material from the ranges its
// roughness, metallic and transmission take over the surface (Material::roughnessBounds() ...:
// the factors, or factor x texel range where the importer decoded a texture). A texture that
// makes a parameter vary adds kReasonTextureScaled; a roughness range straddling
// specularRoughness makes a material with a specular part Mixed (docs/materials.md, "Textures").
// A smooth KHR_materials_clearcoat (clearcoat > 0 somewhere, clearcoatRoughness <=
// specularRoughness somewhere) adds kReasonClearcoat and makes a Diffuse base Mixed. alphaMode
// and dispersion do not change the class. Throws std::invalid_argument (naming the material) for
// parameters outside glTF's ranges, a range outside [0, its factor], or thresholds outside [0, 1].
void classifyMaterial(Material& m, const ClassifyThresholds& t = {});
// Every material of the scene. Throws BakeError naming the file and the material; validates all
// materials before changing any.
void classifyMaterials(Scene& scene, const ClassifyThresholds& t = {});

}  // namespace caustics::bake
