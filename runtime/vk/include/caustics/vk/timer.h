// GPU timing with timestamp queries: named scopes -> milliseconds.
//
//   GpuTimer timer(device, 16, "frame");
//   timer.cmdReset(cmd);
//   { auto s = timer.cmdScope(cmd, "caustic trace"); ...record... }
//   ...submit, wait...
//   for (auto& t : timer.resolve()) printf("%s %.3f ms\n", t.name.c_str(), t.ms);
//
// Both timestamps of a scope are written at ALL_COMMANDS: the begin waits for earlier work, so a
// scope measures its own commands, not the tail of the previous pass. Ticks convert with
// timestampPeriod (ns per tick); differences are taken modulo 2^timestampValidBits so a counter
// wrap inside a scope still gives the right interval.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "caustics/vk/commands.h"

namespace caustics::vk {

class Device;

// (end - begin) in milliseconds for counters with `validBits` significant bits (1..64).
double timestampDeltaMs(uint64_t begin, uint64_t end, uint32_t validBits, float periodNs);

struct ScopeTime {
  std::string name;
  double ms = 0.0;
};

class GpuTimer {
 public:
  // Throws when the queue has no timestamps (timestampValidBits == 0); check supported() first.
  GpuTimer(Device& device, uint32_t maxScopes, std::string name);
  static bool supported(const Device& device);

  // Starts a new set of scopes: resets the queries (recorded into `cmd`) and forgets old names.
  void cmdReset(CommandBuffer& cmd);
  uint32_t cmdBegin(CommandBuffer& cmd, std::string_view name);
  void cmdEnd(CommandBuffer& cmd, uint32_t scope);

  // RAII scope: begin on construction, end on destruction; also a debug-utils label.
  class Scope {
   public:
    Scope(GpuTimer& timer, CommandBuffer& cmd, std::string_view name);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    GpuTimer& m_timer;
    CommandBuffer& m_cmd;
    uint32_t m_scope;
  };
  Scope cmdScope(CommandBuffer& cmd, std::string_view name) { return Scope(*this, cmd, name); }

  // Waits for the results of every scope begun since cmdReset (the submission must have been made)
  // and returns them in begin order.
  std::vector<ScopeTime> resolve() const;

 private:
  Device& m_device;
  QueryPool m_pool;
  uint32_t m_maxScopes;
  std::string m_name;
  std::vector<std::string> m_names;
  std::vector<bool> m_ended;
};

}  // namespace caustics::vk
