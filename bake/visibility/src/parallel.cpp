#include "parallel.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

namespace caustics::bake::detail {

uint32_t resolveThreadCount(uint32_t requested) {
  if (requested > 0) return requested;
  if (const char* env = std::getenv("CAUSTICS_BAKE_THREADS")) {
    std::string_view text(env);
    uint32_t value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc() && end == text.data() + text.size() && value > 0) return value;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallelForChunks(uint32_t threads, size_t chunkCount, const std::function<void(size_t)>& fn) {
  parallelForChunks(threads, chunkCount, [&fn](size_t chunk, uint32_t) { fn(chunk); });
}

void parallelForChunks(uint32_t threads, size_t chunkCount,
                       const std::function<void(size_t, uint32_t)>& fn) {
  const size_t workers = std::min<size_t>(std::max(1u, threads), chunkCount);
  if (workers <= 1) {
    for (size_t c = 0; c < chunkCount; ++c)
      fn(c, 0);
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&](uint32_t worker) {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunkCount) return;
      try {
        fn(c, worker);
      } catch (...) {
        std::lock_guard lock(errorMutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (size_t i = 0; i + 1 < workers; ++i)
      pool.emplace_back(work, static_cast<uint32_t>(i + 1));
  } catch (...) {  // no more threads: stop the started ones before reporting
    failed.store(true);
    for (std::thread& t : pool)
      t.join();
    throw;
  }
  work(0);
  for (std::thread& t : pool)
    t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace caustics::bake::detail
