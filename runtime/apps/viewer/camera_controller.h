// Fly and orbit camera of the viewer (pure: no window, no GPU; tested in tests/runtime/viewer).
//
// State: a target point, a distance, yaw and pitch of the view direction. Orbit (LMB drag) turns
// the eye around the fixed target; fly (RMB + mouse) turns the view around the fixed eye; WASD/QE
// move eye and target together; the wheel scales the distance. Pitch stays inside (-89, 89)
// degrees so the view never flips over the pole.
#pragma once

#include <glm/glm.hpp>

namespace caustics::viewer {

class CameraController {
 public:
  // Radians per pixel of mouse motion.
  static constexpr float kRadiansPerPixel = 0.005f;
  static constexpr float kMaxPitch = 1.5533430f;  // 89 degrees

  void setLookAt(const glm::vec3& eye, const glm::vec3& target);
  // From a camera -> world transform (looking down local -z); `distance` to the orbit target.
  // Until the camera moves, cameraToWorld() returns this transform bit for bit (the viewer then
  // renders the very camera caustics-render does: rebuilding it from yaw and pitch rounds
  // differently, which a chaotic path, many bounces inside glass, turns into a different pixel).
  void setCameraToWorld(const glm::mat4& cameraToWorld, float distance);

  // Orbit: the eye moves on the sphere around the target.
  void orbit(float dxPixels, float dyPixels);
  // Fly look: the view turns around the eye (the target moves).
  void look(float dxPixels, float dyPixels);
  // Wheel: distance *= 0.9^steps (towards the target for steps > 0), at least minDistance.
  void zoom(float steps, float minDistance = 1e-3f);
  // Fly move in the camera frame (forward = view direction, right, world up), `amount` in world
  // units per unit axis value.
  void move(float forward, float right, float up, float amount);
  // Pan: eye and target move in the view plane by screen pixels (tanHalfFovY, image height).
  void pan(float dxPixels, float dyPixels, float tanHalfFovY, float heightPixels);

  glm::vec3 eye() const;
  glm::vec3 target() const { return m_target; }
  glm::vec3 forward() const;
  glm::vec3 right() const;
  glm::vec3 up() const;  // the camera's up (orthogonal to forward)
  float distance() const { return m_distance; }
  float yaw() const { return m_yaw; }
  float pitch() const { return m_pitch; }
  glm::mat4 cameraToWorld() const;

 private:
  glm::vec3 m_target{0.0f};
  bool m_exact = false;  // cameraToWorld() is m_exactToWorld (no move since it was set)
  glm::mat4 m_exactToWorld{1.0f};
  float m_distance = 1.0f;
  float m_yaw = 0.0f;    // around +y; 0 looks down -z
  float m_pitch = 0.0f;  // positive looks up
};

// A point moved in the camera's view plane by a mouse drag (the light drag): the displacement
// of `dxPixels, dyPixels` at the point's depth (pinhole camera, vertical tanHalfFovY).
glm::vec3 dragInViewPlane(const glm::vec3& point, const CameraController& camera, float dxPixels,
                          float dyPixels, float tanHalfFovY, float heightPixels);

}  // namespace caustics::viewer
