#include "camera_controller.h"

#include <algorithm>
#include <cmath>

#include "caustics/passes/renderer.h"

namespace caustics::viewer {

glm::vec3 CameraController::forward() const {
  return {-std::sin(m_yaw) * std::cos(m_pitch), std::sin(m_pitch),
          -std::cos(m_yaw) * std::cos(m_pitch)};
}

glm::vec3 CameraController::right() const {
  return {std::cos(m_yaw), 0.0f, -std::sin(m_yaw)};
}

glm::vec3 CameraController::up() const {
  return glm::cross(right(), forward());
}

glm::vec3 CameraController::eye() const {
  return m_target - m_distance * forward();
}

void CameraController::setLookAt(const glm::vec3& eye, const glm::vec3& target) {
  glm::vec3 d = target - eye;
  float len = glm::length(d);
  if (!(len > 1e-6f)) {
    d = {0.0f, 0.0f, -1.0f};
    len = 1.0f;
  }
  d /= len;
  m_target = eye + len * d;
  m_distance = len;
  m_pitch = std::clamp(std::asin(std::clamp(d.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
  m_yaw = std::atan2(-d.x, -d.z);
  m_exact = false;
}

void CameraController::setCameraToWorld(const glm::mat4& cameraToWorld, float distance) {
  const glm::vec3 eye(cameraToWorld[3]);
  const glm::vec3 fwd = -glm::normalize(glm::vec3(cameraToWorld[2]));
  setLookAt(eye, eye + std::max(distance, 1e-3f) * fwd);
  m_exact = true;
  m_exactToWorld = cameraToWorld;
}

void CameraController::orbit(float dxPixels, float dyPixels) {
  m_exact = false;
  // The scene follows the mouse: dragging down lifts the eye (looks more from above).
  m_yaw -= dxPixels * kRadiansPerPixel;
  m_pitch = std::clamp(m_pitch - dyPixels * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
}

void CameraController::look(float dxPixels, float dyPixels) {
  m_exact = false;
  const glm::vec3 e = eye();
  m_yaw -= dxPixels * kRadiansPerPixel;
  m_pitch = std::clamp(m_pitch - dyPixels * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
  m_target = e + m_distance * forward();
}

void CameraController::zoom(float steps, float minDistance) {
  m_exact = false;
  m_distance = std::max(m_distance * std::pow(0.9f, steps), minDistance);
}

void CameraController::move(float fwdAxis, float rightAxis, float upAxis, float amount) {
  m_exact = false;
  const glm::vec3 delta =
      amount * (fwdAxis * forward() + rightAxis * right() + upAxis * glm::vec3(0, 1, 0));
  m_target += delta;
}

void CameraController::pan(float dxPixels, float dyPixels, float tanHalfFovY, float heightPixels) {
  m_exact = false;
  m_target = dragInViewPlane(m_target, *this, -dxPixels, -dyPixels, tanHalfFovY, heightPixels);
}

glm::mat4 CameraController::cameraToWorld() const {
  if (m_exact) return m_exactToWorld;
  return passes::lookAtCameraToWorld(eye(), m_target, up());
}

glm::vec3 dragInViewPlane(const glm::vec3& point, const CameraController& camera, float dxPixels,
                          float dyPixels, float tanHalfFovY, float heightPixels) {
  // At depth z a pixel spans 2 z tan(fov/2) / height world units (pinhole projection).
  const float depth = std::max(glm::dot(point - camera.eye(), camera.forward()), 1e-4f);
  const float worldPerPixel = 2.0f * depth * tanHalfFovY / std::max(heightPixels, 1.0f);
  // Screen y grows downwards.
  return point + worldPerPixel * (dxPixels * camera.right() - dyPixels * camera.up());
}

}  // namespace caustics::viewer
