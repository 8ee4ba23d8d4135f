// Names of the package's enums, as they appear in error messages, bake reports and logs. Unknown
// values (a corrupt cast, a newer enum) get "unknown" rather than UB or an empty string.
#include "caustics/formats/package.h"

namespace caustics::formats {

const char* toString(SectionType t) {
  switch (t) {
    case SectionType::SourceIdentity:
      return "source_identity";
    case SectionType::Materials:
      return "materials";
    case SectionType::Lights:
      return "lights";
    case SectionType::TextureArrays:
      return "texture_arrays";
    case SectionType::LightViews:
      return "light_views";
    case SectionType::SpecularInstances:
      return "specular_instances";
    case SectionType::Instances:
      return "instances";
    case SectionType::AsInstances:
      return "as_instances";
    case SectionType::Meshes:
      return "meshes";
    case SectionType::Vertices:
      return "vertices";
    case SectionType::Indices:
      return "indices";
    case SectionType::Cameras:
      return "cameras";
    case SectionType::Environment:
      return "environment";
  }
  return "unknown";
}

const char* toString(MaterialClass c) {
  switch (c) {
    case MaterialClass::Diffuse:
      return "diffuse";
    case MaterialClass::Specular:
      return "specular";
    case MaterialClass::Mixed:
      return "mixed";
  }
  return "unknown";
}

const char* toString(AlphaMode m) {
  switch (m) {
    case AlphaMode::Opaque:
      return "opaque";
    case AlphaMode::Mask:
      return "mask";
    case AlphaMode::Blend:
      return "blend";
  }
  return "unknown";
}

const char* toString(TextureSlot s) {
  switch (s) {
    case kSlotBaseColor:
      return "baseColor";
    case kSlotMetallicRoughness:
      return "metallicRoughness";
    case kSlotNormal:
      return "normal";
    case kSlotTransmission:
      return "transmission";
    case kSlotEmissive:
      return "emissive";
    case kSlotClearcoat:
      return "clearcoat";
    case kSlotClearcoatRoughness:
      return "clearcoatRoughness";
    case kSlotClearcoatNormal:
      return "clearcoatNormal";
    case kTextureSlotCount:
      break;
  }
  return "unknown";
}

const char* toString(LightType t) {
  switch (t) {
    case LightType::Point:
      return "point";
    case LightType::Spot:
      return "spot";
    case LightType::Directional:
      return "directional";
    case LightType::Area:
      return "area";
  }
  return "unknown";
}

const char* toString(CullReason r) {
  switch (r) {
    case CullReason::None:
      return "none";
    case CullReason::NoSpecularInScene:
      return "no_specular_in_scene";
    case CullReason::NoSpecularVisible:
      return "no_specular_visible";
    case CullReason::ZeroIntensity:
      return "zero_intensity";
  }
  return "unknown";
}

const char* toString(Projection p) {
  switch (p) {
    case Projection::Perspective:
      return "perspective";
    case Projection::Orthographic:
      return "orthographic";
  }
  return "unknown";
}

}  // namespace caustics::formats
