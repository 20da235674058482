/** @brief ChunkPool: persistent helper threads that share a loop's chunks with the caller. */
#pragma once

#include <atomic>
#include <cstdint>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace ins_ndt_fdie {

/**
 * Runs fn(chunk) for chunk = 0..count-1 on the calling thread and `helpers` persistent
 * threads. Chunks are claimed one at a time from a shared counter, and the caller waits only
 * for chunks a helper has already claimed: a helper the OS has not scheduled yet (a busy
 * machine) delays nothing, the caller runs its share. OpenMP's closing barrier instead waits
 * for every thread of the team, so on a loaded 2-core machine 2 threads ran several times
 * slower than 1 (128 vs 28 ms for the outdoor pair). Results must not depend on which thread
 * ran a chunk (each chunk writes its own output). One loop at a time: a caller that finds
 * the pool busy (another thread is running a loop) runs its loop alone.
 */
class ChunkPool {
 public:
  explicit ChunkPool(int helpers);
  ~ChunkPool();
  ChunkPool(const ChunkPool&) = delete;
  ChunkPool& operator=(const ChunkPool&) = delete;

  int helpers() const { return static_cast<int>(threads_.size()); }
  void run(int count, const std::function<void(int)>& fn);

 private:
  /** One run(): its own counters, so a helper still holding an old loop claims nothing new. */
  struct Loop {
    const std::function<void(int)>* fn = nullptr;
    int count = 0;
    std::atomic<int> next{0};
    std::atomic<int> finished{0};
  };
  void helperLoop();
  /** Claims and runs chunks of `loop` until none is left. */
  void work(Loop& loop);

  std::vector<std::thread> threads_;
  std::mutex busy_;  // held by the caller for the whole loop
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool stop_ = false;
  std::shared_ptr<Loop> loop_;  // guarded by mutex_: the current loop
  uint64_t generation_ = 0;     // guarded by mutex_: loops started
};

}  // namespace ins_ndt_fdie
