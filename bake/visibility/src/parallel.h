// A minimal fork-join over fixed chunks, the only threading the visibility module uses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

namespace caustics::bake::detail {

// requested > 0: itself; 0: $CAUSTICS_BAKE_THREADS when it holds a positive integer, else
// std::thread::hardware_concurrency() (at least 1).
uint32_t resolveThreadCount(uint32_t requested);

// Calls fn(chunk) once for every chunk in [0, chunkCount) on up to `threads` threads (the caller's
// thread is one of them). Chunks are fixed by the caller and claimed from an atomic counter, so a
// result that depends only on the chunk index is identical for any thread count or schedule.
// The first exception thrown by fn stops the remaining chunks and is rethrown here.
void parallelForChunks(uint32_t threads, size_t chunkCount, const std::function<void(size_t)>& fn);
// As above, and tells fn which worker (0 .. min(threads, chunkCount) - 1) runs the chunk, so that
// callers can keep per-worker scratch memory. Results must still depend on the chunk only.
void parallelForChunks(uint32_t threads, size_t chunkCount,
                       const std::function<void(size_t chunk, uint32_t worker)>& fn);

}  // namespace caustics::bake::detail
