// Staging uploads and readback.
//
// StagingBatch collects copies into and out of GPU-only resources, each through its own
// host-visible staging buffer, records them into one command buffer and keeps the staging memory
// alive until the work has finished. The free functions are one-shot conveniences: they write
// host-visible buffers directly and use a batch (one submit + wait) otherwise.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

#include "caustics/vk/commands.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {

class Device;

class StagingBatch {
 public:
  explicit StagingBatch(Device& device) : m_device(&device) {}

  // Queue a copy of `bytes` into `dst` at `dstOffset`; the bytes are copied now.
  void upload(Buffer& dst, std::span<const std::byte> bytes, VkDeviceSize dstOffset = 0);
  // All layers of mip 0 from tightly packed texels (layer after layer); leaves the image in
  // `finalState`.
  void upload(Image& dst, std::span<const std::byte> texels, const ResourceState& finalState);
  // Queue a copy out of `src`; fetch the bytes with readback(index) after the work has finished.
  size_t download(Buffer& src, VkDeviceSize offset = 0, VkDeviceSize size = VK_WHOLE_SIZE);
  size_t download(Image& src);  // all layers of mip 0, tightly packed

  // Records every queued copy (with the barriers around them) into `cmd`.
  void cmdRecord(CommandBuffer& cmd);
  // Records, submits and waits.
  void submitAndWait();
  std::vector<std::byte> readback(size_t index) const;

 private:
  struct Copy {
    enum class Kind { BufferUpload, ImageUpload, BufferDownload, ImageDownload };
    Kind kind = Kind::BufferUpload;
    Buffer* buffer = nullptr;
    Image* image = nullptr;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    ResourceState finalState;
    std::unique_ptr<Buffer> staging;
  };
  Device* m_device;
  std::vector<Copy> m_copies;
  std::vector<size_t> m_downloads;  // index into m_copies per download()
};

// Host-visible: memcpy. Otherwise a staging copy, submitted and waited for.
void uploadBuffer(Device& device, Buffer& dst, std::span<const std::byte> bytes,
                  VkDeviceSize dstOffset = 0);
template <class T, size_t N>
void uploadBuffer(Device& device, Buffer& dst, std::span<T, N> items, VkDeviceSize dstOffset = 0) {
  uploadBuffer(device, dst, std::as_bytes(std::span<const T, N>(items)), dstOffset);
}
// The GPU writes to read must have finished (e.g. the submitOnce that made them returned), and
// have been recorded with transition() so the tracked state knows them. Host-visible: a host-read
// barrier when the GPU wrote (one small submission), then invalidate + memcpy; otherwise a staging
// copy, submitted and waited for.
std::vector<std::byte> readBuffer(Device& device, Buffer& src, VkDeviceSize offset = 0,
                                  VkDeviceSize size = VK_WHOLE_SIZE);
template <class T>
std::vector<T> readBufferAs(Device& device, Buffer& src) {
  const std::vector<std::byte> bytes = readBuffer(device, src);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

}  // namespace caustics::vk
