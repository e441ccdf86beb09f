#pragma once
// The core's one way to use threads: a fixed team of threads that runs jobs together, and
// parallel_for on top of it. The calling thread is member 0. Between jobs the other members spin
// for a short while and then sleep on a futex, so jobs in quick succession cost no system call and
// an idle team costs nothing. Inside a job the members can meet (a barrier): a job that runs many
// rounds (the simulator runs one job per run, meeting once per step) pays one exchange of cache
// lines per round instead of a job's start and end. Jobs must partition their writes by member:
// the team only orders them (everything a member wrote before the job ended, or before it came to
// a meeting, is visible to the caller when run() returns, or to every member after the meeting).
// Measurements of the team: bench/bench_worker_team.cpp.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace windres {

// Tells the core that this thread is spinning on a flag (the pause instruction; elsewhere a yield).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// The machine's hardware threads (at least 1).
int hardware_threads();

class WorkerTeam {
 public:
  explicit WorkerTeam(int size);  // size >= 1; starts size - 1 threads
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  int size() const { return size_; }
  // Calls job(member) for every member 0..size-1 concurrently; returns when all have finished.
  // An exception thrown by a member is rethrown here (the first one, if several threw).
  template <class F>
  void run(F& job) {
    run_erased([](void* ctx, int member) { (*static_cast<F*>(ctx))(member); }, &job);
  }
  // Calls task(k) for k in [0, count), member m taking k = m, m + size, m + 2 size, ...: the same
  // member always gets the same tasks, so a caller can keep per-task data warm in its cache.
  template <class F>
  void for_each_dealt(int count, F&& task) {
    auto job = [&](int member) {
      for (int k = member; k < count; k += size_) task(k);
    };
    run(job);
  }
  // Inside a job: waits until every member has come to as many meetings in this job as `member`
  // (which must be the caller's own member number). False if a member's job threw: the others
  // then leave the job (the error reaches the caller of run()).
  bool meet(int member);

 private:
  using Erased = void (*)(void*, int);
  void run_erased(Erased fn, void* ctx);
  void worker(int member);
  void call(int member) noexcept;

  // Written by the caller, read by the members (one cache line), and written by the members, read
  // by the caller (another): a line that crosses between cores is slow (see the bench).
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // bumped once per job; 32 bits: a futex word
  bool stop_ = false;  // written before the last generation bump
  std::atomic<bool> failed_{false};  // a member's job threw (reset when a job starts)
  Erased fn_ = nullptr;
  void* ctx_ = nullptr;
  int size_ = 1;
  alignas(64) std::atomic<int> pending_{0};
  std::atomic<int> sleepers_{0};
  alignas(64) std::mutex error_mutex_;
  std::exception_ptr error_;
  // The meetings each member came to in this job, one cache line per member: a member writes only
  // its own and reads the others'.
  struct alignas(64) Meetings {
    std::atomic<std::uint64_t> count{0};
  };
  std::vector<Meetings> meetings_;
  std::vector<std::thread> threads_;
};

// Runs body(i) for i in [0, n) on `threads` threads (0: the hardware threads), each taking the
// next index as it finishes one (for bodies of uneven cost); rethrows the first exception.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

}  // namespace windres
