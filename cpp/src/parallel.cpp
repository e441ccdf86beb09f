#include "windres/parallel.hpp"

#include <algorithm>
#include <chrono>

namespace windres {

namespace {
// How long a waiting thread spins before it yields or sleeps: longer than the serial part of a
// step of a large swarm, short enough not to starve other processes when the machine is busy.
constexpr auto kSpin = std::chrono::microseconds(50);

// Spins until ready() or kSpin has passed (the clock is read every 64 pauses); true if ready.
template <class Ready>
bool spin_until(Ready&& ready) {
  const auto start = std::chrono::steady_clock::now();
  for (unsigned k = 1;; ++k) {
    if (ready()) return true;
    cpu_relax();
    if ((k & 63) == 0 && std::chrono::steady_clock::now() - start > kSpin) return ready();
  }
}
}  // namespace

int hardware_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

WorkerTeam::WorkerTeam(int size) : size_(std::max(1, size)), meetings_(size_) {
  threads_.reserve(size_ - 1);
  try {
    for (int m = 1; m < size_; ++m) threads_.emplace_back([this, m] { worker(m); });
  } catch (...) {
    size_ = 1 + static_cast<int>(threads_.size());  // run with the threads that did start
  }
}

WorkerTeam::~WorkerTeam() {
  if (threads_.empty()) return;
  stop_ = true;
  generation_.fetch_add(1, std::memory_order_seq_cst);
  generation_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerTeam::call(int member) noexcept {
  try {
    fn_(ctx_, member);
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    failed_.store(true, std::memory_order_release);  // the others leave their meetings
  }
}

bool WorkerTeam::meet(int member) {
  if (size_ == 1) return true;
  std::atomic<std::uint64_t>& mine = meetings_[member].count;
  const std::uint64_t count = mine.load(std::memory_order_relaxed) + 1;
  mine.store(count, std::memory_order_release);  // publishes what this member wrote before
  for (int other = 0; other < size_; ++other) {
    if (other == member) continue;
    const std::atomic<std::uint64_t>& theirs = meetings_[other].count;
    auto came = [&] {
      return theirs.load(std::memory_order_acquire) >= count || failed_.load(std::memory_order_acquire);
    };
    if (!spin_until(came))
      while (!came()) std::this_thread::yield();  // a member was preempted: give it the core
  }
  return !failed_.load(std::memory_order_acquire);
}

void WorkerTeam::run_erased(Erased fn, void* ctx) {
  if (size_ == 1) {
    fn(ctx, 0);
    return;
  }
  fn_ = fn;
  ctx_ = ctx;
  // The members are between jobs: none reads these until the generation bump publishes them.
  failed_.store(false, std::memory_order_relaxed);
  for (Meetings& m : meetings_) m.count.store(0, std::memory_order_relaxed);
  pending_.store(size_ - 1, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_seq_cst);  // publishes fn_, ctx_ (release)
  if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
  call(0);
  auto finished = [this] { return pending_.load(std::memory_order_acquire) == 0; };
  if (!spin_until(finished))
    while (!finished()) std::this_thread::yield();  // a member was preempted: give it the core
  if (error_) {
    std::exception_ptr e;
    std::swap(e, error_);
    std::rethrow_exception(e);
  }
}

void WorkerTeam::worker(int member) {
  std::uint32_t seen = 0;
  while (true) {
    auto posted = [&] { return generation_.load(std::memory_order_acquire) != seen; };
    while (!spin_until(posted)) {
      // Dekker with run_erased (all seq_cst): either it sees the sleeper, or we see the new job.
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      if (generation_.load(std::memory_order_seq_cst) == seen) generation_.wait(seen, std::memory_order_seq_cst);
      sleepers_.fetch_sub(1, std::memory_order_seq_cst);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    call(member);
    pending_.fetch_sub(1, std::memory_order_release);
  }
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  if (threads <= 0) threads = hardware_threads();
  threads = static_cast<int>(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto job = [&](int) {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {  // the other indices still run, as with one thread up to the failure
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  WorkerTeam team(threads);
  team.run(job);
  if (error) std::rethrow_exception(error);
}

}  // namespace windres
