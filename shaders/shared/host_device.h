// The layer that lets one header describe a GPU struct for both C++ and GLSL.
//
// Rules for shared structs (shaders/shared/*.h):
// - Buffers use the scalar block layout (GL_EXT_scalar_block_layout; the device requires
//   scalarBlockLayout): members are aligned to their component size, so a vec3 is 12 bytes, exactly
//   like glm::vec3. Pad explicitly (`uint _pad0;`) where a member should start on 16 bytes for
//   speed or to match an std430 block.
// - No bool (4 bytes in GLSL, 1 in C++): use uint. Device addresses are uint64_t.
// - Every struct gets CAUSTICS_ASSERT_SIZE(Type, bytes): C++ checks the size the GLSL side assumes.
// - GLSL: include shared headers before any code (they may enable extensions).
#ifndef CAUSTICS_SHADERS_SHARED_HOST_DEVICE_H
#define CAUSTICS_SHADERS_SHARED_HOST_DEVICE_H

#ifdef __cplusplus

#include <cstdint>
#include <type_traits>

#include <glm/glm.hpp>

namespace caustics::shader {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using ivec2 = glm::ivec2;
using ivec3 = glm::ivec3;
using ivec4 = glm::ivec4;
using uvec2 = glm::uvec2;
using uvec3 = glm::uvec3;
using uvec4 = glm::uvec4;
using mat3 = glm::mat3;  // NOTE: 36 bytes in C++, 36 in scalar layout, 48 in std430
using mat4 = glm::mat4;  // column-major in both languages
}  // namespace caustics::shader

#define CAUSTICS_SHADER_BEGIN namespace caustics::shader {
#define CAUSTICS_SHADER_END }
#define CAUSTICS_CONST(type, name, value) inline constexpr type name = (value)
#define CAUSTICS_ASSERT_SIZE(type, bytes)                                                  \
  static_assert(sizeof(type) == (bytes), #type ": C++ size differs from the GLSL layout"); \
  static_assert(std::is_trivially_copyable_v<type>, #type " must be trivially copyable")

#else  // GLSL

#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#define CAUSTICS_SHADER_BEGIN
#define CAUSTICS_SHADER_END
#define CAUSTICS_CONST(type, name, value) const type name = (value)
#define CAUSTICS_ASSERT_SIZE(type, bytes)

#endif

#endif  // CAUSTICS_SHADERS_SHARED_HOST_DEVICE_H
