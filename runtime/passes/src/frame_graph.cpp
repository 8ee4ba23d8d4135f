#include <optional>
#include <stdexcept>
#include <utility>

#include "caustics/passes/pass.h"
#include "caustics/vk/device.h"

namespace caustics::passes {

void FrameResources::set(const std::string& name, vk::Image& image) {
  m_images[name] = &image;
}
void FrameResources::set(const std::string& name, vk::Buffer& buffer) {
  m_buffers[name] = &buffer;
}

bool FrameResources::has(const std::string& name) const {
  return m_images.count(name) != 0 || m_buffers.count(name) != 0;
}

vk::Image& FrameResources::image(const std::string& name) const {
  const auto it = m_images.find(name);
  if (it == m_images.end()) {
    throw std::runtime_error("frame resource '" + name + "' is not a registered image" +
                             (m_buffers.count(name) ? " (it is a buffer)" : ""));
  }
  return *it->second;
}

vk::Buffer& FrameResources::buffer(const std::string& name) const {
  const auto it = m_buffers.find(name);
  if (it == m_buffers.end()) {
    throw std::runtime_error("frame resource '" + name + "' is not a registered buffer" +
                             (m_images.count(name) ? " (it is an image)" : ""));
  }
  return *it->second;
}

void FrameGraph::add(std::unique_ptr<Pass> pass) {
  m_passes.push_back(std::move(pass));
}

void FrameGraph::setScene(scene::GpuScene& scene, FrameResources& resources,
                          const FrameSettings& settings) {
  // In order: a pass may look up the outputs of the passes before it.
  for (auto& p : m_passes)
    p->setScene(scene, resources, settings);
}

namespace {
void transitionUse(const Pass& pass, const ResourceUse& use, FrameContext& ctx) {
  if (!ctx.resources.has(use.name)) {
    if (use.optional) return;
    throw std::runtime_error("pass '" + std::string(pass.name()) + "' needs resource '" + use.name +
                             "', which no pass registered");
  }
  if (use.kind == ResourceKind::Image) {
    ctx.cmd.transition(ctx.resources.image(use.name), use.state);
  } else {
    ctx.cmd.transition(ctx.resources.buffer(use.name), use.state);
  }
}
}  // namespace

std::vector<std::string> FrameGraph::execute(FrameContext& ctx, vk::GpuTimer* timer) {
  std::vector<std::string> ran;
  for (auto& p : m_passes) {
    if (!p->enabled(ctx)) continue;
    const PassIo io = p->io();
    for (const auto& use : io.inputs)
      transitionUse(*p, use, ctx);
    for (const auto& use : io.outputs)
      transitionUse(*p, use, ctx);
    {
      std::optional<vk::GpuTimer::Scope> scope;
      if (timer) scope.emplace(*timer, ctx.cmd, p->name());
      // The scope's begin timestamp must follow the barriers.
      ctx.cmd.flushBarriers();
      p->execute(ctx);
    }
    ran.emplace_back(p->name());
    if (p->hostStepAfter()) {
      // Submit what is recorded, wait, let the pass read its results, go on in a fresh command
      // buffer (ctx.cmd now holds it; the caller submits it as before).
      ctx.cmd.flushBarriers();
      vk::CommandBuffer next = ctx.device.beginCommands("frame (after host step)");
      std::swap(ctx.cmd, next);
      ctx.device.submit(std::move(next)).wait();
      p->hostStep(ctx);
    }
  }
  return ran;
}

}  // namespace caustics::passes
