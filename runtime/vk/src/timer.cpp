#include "caustics/vk/timer.h"

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

double timestampDeltaMs(uint64_t begin, uint64_t end, uint32_t validBits, float periodNs) {
  if (validBits == 0 || validBits > 64) {
    fail("timestampDeltaMs: timestampValidBits " + std::to_string(validBits) + " is outside 1..64");
  }
  const uint64_t mask = validBits == 64 ? ~uint64_t(0) : (uint64_t(1) << validBits) - 1;
  // Unsigned subtraction modulo 2^64, then modulo 2^validBits: correct across one wrap.
  const uint64_t ticks = ((end & mask) - (begin & mask)) & mask;
  return static_cast<double>(ticks) * static_cast<double>(periodNs) * 1e-6;
}

bool GpuTimer::supported(const Device& device) {
  return device.caps().timestampValidBits > 0 && device.caps().timestampPeriodNs > 0.0f;
}

GpuTimer::GpuTimer(Device& device, uint32_t maxScopes, std::string name)
    : m_device(device), m_maxScopes(maxScopes), m_name(std::move(name)) {
  if (!supported(device)) {
    fail("GpuTimer '" + m_name + "': the queue family of '" + device.caps().name +
         "' has no timestamps (timestampValidBits " +
         std::to_string(device.caps().timestampValidBits) + ")");
  }
  if (maxScopes == 0) fail("GpuTimer '" + m_name + "': maxScopes is 0");
  m_pool = QueryPool(device, VK_QUERY_TYPE_TIMESTAMP, 2 * maxScopes, m_name);
}

void GpuTimer::cmdReset(CommandBuffer& cmd) {
  cmd.resetQueries(m_pool, 0, m_pool.count());
  m_names.clear();
  m_ended.clear();
}

uint32_t GpuTimer::cmdBegin(CommandBuffer& cmd, std::string_view name) {
  if (m_names.size() >= m_maxScopes) {
    fail("GpuTimer '" + m_name + "': scope '" + std::string(name) + "' exceeds maxScopes " +
         std::to_string(m_maxScopes));
  }
  const auto scope = static_cast<uint32_t>(m_names.size());
  m_names.emplace_back(name);
  m_ended.push_back(false);
  cmd.writeTimestamp(m_pool, 2 * scope, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  return scope;
}

void GpuTimer::cmdEnd(CommandBuffer& cmd, uint32_t scope) {
  if (scope >= m_names.size() || m_ended[scope]) {
    fail("GpuTimer '" + m_name + "': cmdEnd(" + std::to_string(scope) +
         ") without a matching open scope");
  }
  m_ended[scope] = true;
  cmd.writeTimestamp(m_pool, 2 * scope + 1, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
}

GpuTimer::Scope::Scope(GpuTimer& timer, CommandBuffer& cmd, std::string_view name)
    : m_timer(timer), m_cmd(cmd), m_scope(timer.cmdBegin(cmd, name)) {
  cmd.beginLabel(name);
}

GpuTimer::Scope::~Scope() {
  m_cmd.endLabel();
  m_timer.cmdEnd(m_cmd, m_scope);
}

std::vector<ScopeTime> GpuTimer::resolve() const {
  std::vector<ScopeTime> out;
  if (m_names.empty()) return out;
  for (size_t i = 0; i < m_names.size(); ++i) {
    if (!m_ended[i]) fail("GpuTimer '" + m_name + "': scope '" + m_names[i] + "' was never ended");
  }
  const auto count = static_cast<uint32_t>(2 * m_names.size());
  std::vector<uint64_t> ticks(count);
  m_pool.results(0, count, ticks, true);
  const DeviceCapabilities& caps = m_device.caps();
  for (size_t i = 0; i < m_names.size(); ++i) {
    out.push_back({m_names[i], timestampDeltaMs(ticks[2 * i], ticks[2 * i + 1],
                                                caps.timestampValidBits, caps.timestampPeriodNs)});
  }
  return out;
}

}  // namespace caustics::vk
