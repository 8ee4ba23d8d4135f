#include "caustics/vk/transfer.h"

#include <cstring>
#include <set>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

namespace {

VkDeviceSize imageBytes(const Image& image) {
  const uint32_t texel = texelSize(image.format());
  if (texel == 0) {
    fail("image '" + image.name() + "': staging copies do not support format " +
         std::to_string(image.format()));
  }
  return VkDeviceSize(texel) * image.desc().width * image.desc().height * image.desc().depth *
         image.desc().layers;
}

std::unique_ptr<Buffer> makeStaging(Device& device, VkDeviceSize size, MemoryUsage usage,
                                    const std::string& forName) {
  BufferDesc desc;
  desc.size = size;
  desc.memory = usage;
  desc.name = "staging for " + forName;
  return std::make_unique<Buffer>(device, desc);
}

}  // namespace

void StagingBatch::upload(Buffer& dst, std::span<const std::byte> bytes, VkDeviceSize dstOffset) {
  if (bytes.empty()) return;
  if (dstOffset > dst.size() || bytes.size() > dst.size() - dstOffset) {
    fail("upload to buffer '" + dst.name() + "': " + std::to_string(bytes.size()) +
         " bytes at offset " + std::to_string(dstOffset) + " exceed its size " +
         std::to_string(dst.size()));
  }
  Copy c;
  c.kind = Copy::Kind::BufferUpload;
  c.buffer = &dst;
  c.offset = dstOffset;
  c.size = bytes.size();
  c.staging = makeStaging(*m_device, bytes.size(), MemoryUsage::Upload, dst.name());
  c.staging->write(bytes.data(), bytes.size());
  m_copies.push_back(std::move(c));
}

void StagingBatch::upload(Image& dst, std::span<const std::byte> texels,
                          const ResourceState& finalState) {
  const VkDeviceSize expected = imageBytes(dst);
  if (texels.size() != expected) {
    fail("upload to image '" + dst.name() + "': " + std::to_string(texels.size()) +
         " bytes given, " + std::to_string(expected) + " expected (all layers of mip 0)");
  }
  Copy c;
  c.kind = Copy::Kind::ImageUpload;
  c.image = &dst;
  c.size = expected;
  c.finalState = finalState;
  c.staging = makeStaging(*m_device, expected, MemoryUsage::Upload, dst.name());
  c.staging->write(texels.data(), texels.size());
  m_copies.push_back(std::move(c));
}

size_t StagingBatch::download(Buffer& src, VkDeviceSize offset, VkDeviceSize size) {
  if (size == VK_WHOLE_SIZE) size = offset < src.size() ? src.size() - offset : 0;
  if (size == 0 || offset > src.size() || size > src.size() - offset) {
    fail("download from buffer '" + src.name() + "': " + std::to_string(size) +
         " bytes at offset " + std::to_string(offset) + " (buffer size " +
         std::to_string(src.size()) + ")");
  }
  Copy c;
  c.kind = Copy::Kind::BufferDownload;
  c.buffer = &src;
  c.offset = offset;
  c.size = size;
  c.staging = makeStaging(*m_device, size, MemoryUsage::Readback, src.name());
  m_copies.push_back(std::move(c));
  m_downloads.push_back(m_copies.size() - 1);
  return m_downloads.size() - 1;
}

size_t StagingBatch::download(Image& src) {
  Copy c;
  c.kind = Copy::Kind::ImageDownload;
  c.image = &src;
  c.size = imageBytes(src);
  c.staging = makeStaging(*m_device, c.size, MemoryUsage::Readback, src.name());
  m_copies.push_back(std::move(c));
  m_downloads.push_back(m_copies.size() - 1);
  return m_downloads.size() - 1;
}

void StagingBatch::cmdRecord(CommandBuffer& cmd) {
  auto before = [&cmd](Copy& c) {
    switch (c.kind) {
      case Copy::Kind::BufferUpload:
        cmd.transition(*c.buffer, state::kTransferDst);
        break;
      case Copy::Kind::ImageUpload:
        // An upload replaces every texel: transition from UNDEFINED, discarding old contents.
        c.image->trackedState().layout = VK_IMAGE_LAYOUT_UNDEFINED;
        cmd.transition(*c.image, state::kTransferDst);
        break;
      case Copy::Kind::BufferDownload:
        cmd.transition(*c.buffer, state::kTransferSrc);
        cmd.transition(*c.staging, state::kTransferDst);  // tracked, for the host-read barrier
        break;
      case Copy::Kind::ImageDownload:
        cmd.transition(*c.image, state::kTransferSrc);
        cmd.transition(*c.staging, state::kTransferDst);
        break;
    }
  };
  auto copy = [&cmd](Copy& c) {
    switch (c.kind) {
      case Copy::Kind::BufferUpload:
        cmd.copyBuffer(*c.staging, *c.buffer, 0, c.offset, c.size);
        break;
      case Copy::Kind::ImageUpload:
        cmd.copyBufferToImage(*c.staging, *c.image);
        break;
      case Copy::Kind::BufferDownload:
        cmd.copyBuffer(*c.buffer, *c.staging, c.offset, 0, c.size);
        break;
      case Copy::Kind::ImageDownload:
        cmd.copyImageToBuffer(*c.image, *c.staging);
        break;
    }
  };
  // When every copy touches a different resource, all barriers go first as one batch; a resource
  // used twice (uploaded, then read back) needs its copies ordered, so then each copy gets its own.
  std::set<const void*> resources;
  for (const Copy& c : m_copies) {
    resources.insert(c.buffer ? static_cast<const void*>(c.buffer) : c.image);
  }
  if (resources.size() == m_copies.size()) {
    for (Copy& c : m_copies)
      before(c);
    for (Copy& c : m_copies)
      copy(c);
  } else {
    for (Copy& c : m_copies) {
      before(c);
      copy(c);
    }
  }
  for (Copy& c : m_copies) {
    if (c.kind == Copy::Kind::ImageUpload) cmd.transition(*c.image, c.finalState);
    if (c.kind == Copy::Kind::BufferDownload || c.kind == Copy::Kind::ImageDownload) {
      cmd.transition(*c.staging, state::kHostRead);
    }
  }
  cmd.flushBarriers();
}

void StagingBatch::submitAndWait() {
  m_device->submitOnce([this](CommandBuffer& cmd) { cmdRecord(cmd); }, "staging batch");
}

std::vector<std::byte> StagingBatch::readback(size_t index) const {
  if (index >= m_downloads.size()) {
    fail("StagingBatch::readback(" + std::to_string(index) + "): only " +
         std::to_string(m_downloads.size()) + " download(s) queued");
  }
  const Copy& c = m_copies[m_downloads[index]];
  std::vector<std::byte> out(c.size);
  c.staging->read(out.data(), c.size);
  return out;
}

void uploadBuffer(Device& device, Buffer& dst, std::span<const std::byte> bytes,
                  VkDeviceSize dstOffset) {
  if (dst.hostVisible()) {
    dst.write(bytes.data(), bytes.size(), dstOffset);
    return;
  }
  StagingBatch batch(device);
  batch.upload(dst, bytes, dstOffset);
  batch.submitAndWait();
}

std::vector<std::byte> readBuffer(Device& device, Buffer& src, VkDeviceSize offset,
                                  VkDeviceSize size) {
  if (size == VK_WHOLE_SIZE) size = offset < src.size() ? src.size() - offset : 0;
  if (src.hostVisible()) {
    // GPU writes become host-visible only through a barrier to the host stage.
    const TrackedState& t = src.trackedState();
    if (t.writeAccess != 0 && !(t.readStages & VK_PIPELINE_STAGE_2_HOST_BIT)) {
      device.submitOnce([&src](CommandBuffer& cmd) { cmd.transition(src, state::kHostRead); },
                        "host-read barrier");
    }
    std::vector<std::byte> out(size);
    src.read(out.data(), size, offset);
    return out;
  }
  StagingBatch batch(device);
  const size_t index = batch.download(src, offset, size);
  batch.submitAndWait();
  return batch.readback(index);
}

}  // namespace caustics::vk
