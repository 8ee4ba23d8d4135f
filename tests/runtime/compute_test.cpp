// Compute pipelines, descriptor helpers and the caustic accumulation's two atomic paths: float
// atomics where VK_EXT_shader_atomic_float offers shaderBufferFloat32AtomicAdd, 16.16 fixed-point
// uint atomics everywhere.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "caustics/vk/commands.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/device.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/resources.h"
#include "caustics/vk/timer.h"
#include "caustics/vk/transfer.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

using ComputeTest = VulkanTest;

// Runs `groups` workgroups of 64 invocations of `shader`, each adding `value` to word 0.
uint32_t runAccumulate(vk::Device& device, const std::string& shader, uint32_t groups, float value,
                       double* ms) {
  vk::DescriptorSetLayout setLayout(device,
                                    {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                                      VK_SHADER_STAGE_COMPUTE_BIT, false, false, "accumulator"}},
                                    "accumulate");
  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(float)};
  const VkDescriptorSetLayout setHandle = setLayout.handle();
  vk::PipelineLayout layout(device, std::span(&setHandle, 1), std::span(&range, 1), "accumulate");
  vk::ShaderModule module = vk::ShaderModule::fromFile(device, shader);
  vk::Pipeline pipeline = vk::createComputePipeline(device, layout, module, "accumulate");

  vk::BufferDesc desc;
  desc.size = 16;
  desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.name = "accumulator";
  vk::Buffer accumulator(device, desc);
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&setLayout, 1}};
  vk::DescriptorPool pool(device, sets, "accumulate");
  VkDescriptorSet set = pool.allocate(setLayout, 0, "accumulate");
  vk::DescriptorWriter(setLayout).buffer(0, accumulator).update(device, set);

  vk::GpuTimer timer(device, 1, "accumulate");
  device.submitOnce([&](vk::CommandBuffer& cmd) {
    timer.cmdReset(cmd);
    cmd.transition(accumulator, vk::state::kTransferDst);
    cmd.fillBuffer(accumulator, 0u);
    cmd.transition(accumulator, vk::state::kComputeReadWrite);
    cmd.bindPipeline(pipeline);
    cmd.bindDescriptorSet(pipeline, 0, set);
    cmd.pushConstants(layout, VK_SHADER_STAGE_COMPUTE_BIT, value);
    {
      auto scope = timer.cmdScope(cmd, "accumulate");
      cmd.dispatch(groups);
    }
  });
  *ms = timer.resolve().at(0).ms;
  const std::vector<std::byte> bytes = vk::readBuffer(device, accumulator, 0, 4);
  uint32_t word;
  std::memcpy(&word, bytes.data(), 4);
  return word;
}

TEST_F(ComputeTest, FloatAtomicAddWhereSupported) {
  if (!device().caps().bufferFloat32AtomicAdd) {
    GTEST_SKIP() << "'" << device().caps().name
                 << "' lacks VK_EXT_shader_atomic_float shaderBufferFloat32AtomicAdd; the "
                    "fixed-point path below covers it";
  }
  double ms = 0;
  // 4096 additions of 0.25: every partial sum is exact in float, so the total is exactly 1024.
  const uint32_t word =
      runAccumulate(device(), spirvPath("tests/atomic_float.comp.spv"), 64, 0.25f, &ms);
  float sum;
  std::memcpy(&sum, &word, 4);
  EXPECT_EQ(sum, 1024.0f);
  EXPECT_GT(ms, 0.0);
}

TEST_F(ComputeTest, FixedPointAtomicFallback) {
  double ms = 0;
  const uint32_t word =
      runAccumulate(device(), spirvPath("tests/atomic_fixed.comp.spv"), 64, 0.25f, &ms);
  EXPECT_EQ(word, 1024u << 16);  // 1024.0 in 16.16
  EXPECT_GT(ms, 0.0);
}

TEST_F(ComputeTest, DescriptorWriterChecksTheLayout) {
  vk::DescriptorSetLayout setLayout(
      device(),
      {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, false, false, "data"},
       {1, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, VK_SHADER_STAGE_COMPUTE_BIT, false,
        false, "scene"}},
      "checked");
  vk::BufferDesc desc;
  desc.size = 64;
  desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.name = "data";
  vk::Buffer buffer(device(), desc);
  auto message = [](auto&& fn) -> std::string {
    try {
      fn();
    } catch (const vk::VulkanError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([&] {
              vk::DescriptorWriter(setLayout).buffer(1, buffer);
            }).find("binding 1 ('scene') is ACCELERATION_STRUCTURE, cannot write a buffer"),
            std::string::npos);
  EXPECT_NE(
      message([&] { vk::DescriptorWriter(setLayout).buffer(5, buffer); }).find("has no binding 5"),
      std::string::npos);
  EXPECT_NE(message([&] {
              vk::DescriptorWriter(setLayout).buffer(0, buffer, 0, 65);
            }).find("outside buffer 'data'"),
            std::string::npos);
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&setLayout, 1}};
  vk::DescriptorPool pool(device(), sets, "checked");
  VkDescriptorSet set = pool.allocate(setLayout);
  EXPECT_NE(message([&] {
              vk::DescriptorWriter(setLayout).buffer(0, buffer).update(device(), set);
            }).find("binding 1 ('scene') has 0 of 1 element(s) written"),
            std::string::npos);
}

}  // namespace
}  // namespace caustics::test
