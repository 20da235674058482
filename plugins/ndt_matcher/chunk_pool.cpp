/** @brief ChunkPool: per-loop claim counters, sleeping helpers, no closing barrier. */
#include "chunk_pool.h"

namespace ins_ndt_fdie {

ChunkPool::ChunkPool(int helpers) {
  for (int i = 0; i < helpers; ++i) threads_.emplace_back([this] { helperLoop(); });
}

ChunkPool::~ChunkPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ChunkPool::run(int count, const std::function<void(int)>& fn) {
  if (count <= 0) return;
  std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
  if (threads_.empty() || count == 1 || !busy.owns_lock()) {
    for (int chunk = 0; chunk < count; ++chunk) fn(chunk);
    return;
  }
  auto loop = std::make_shared<Loop>();
  loop->fn = &fn;
  loop->count = count;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    loop_ = loop;
    ++generation_;
  }
  wake_.notify_all();
  work(*loop);
  // Only chunks a helper has claimed are left: wait for those, never for a sleeping helper.
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return loop->finished.load() == count; });
  loop_.reset();
}

void ChunkPool::work(Loop& loop) {
  while (true) {
    const int chunk = loop.next.fetch_add(1);
    if (chunk >= loop.count) return;
    (*loop.fn)(chunk);
    if (loop.finished.fetch_add(1) + 1 == loop.count) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_all();
    }
  }
}

void ChunkPool::helperLoop() {
  uint64_t seen = 0;
  while (true) {
    std::shared_ptr<Loop> loop;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || (loop_ && generation_ != seen); });
      if (stop_) return;
      loop = loop_;
      seen = generation_;
    }
    work(*loop);  // the shared_ptr keeps a finished loop's counters alive
  }
}

}  // namespace ins_ndt_fdie
