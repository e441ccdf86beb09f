#pragma once
// A fixed team of threads that runs jobs together (the simulator runs one per simulation, whose
// members then meet once per step by themselves). The calling thread is member 0. Between jobs the
// other members spin for a short while and then sleep on a futex, so jobs in quick succession cost
// no system call and an idle team costs nothing. Jobs must partition their writes by member: the
// team only orders them (everything a member wrote before the job ended is visible to the caller
// when run() returns).
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace windres::sim {

// Tells the core that this thread is spinning on a flag (the pause instruction; elsewhere a yield).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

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

  // Threads for a simulation of n drones with `requested` threads (0: automatic, one per hardware
  // thread up to 8 from kShareFrom drones on, 1 below, where sharing a step did not pay in
  // bench/bench_sim.py; explicit counts are capped at n).
  static int choose(int requested, int n);
  static constexpr int kShareFrom = 32;

 private:
  using Erased = void (*)(void*, int);
  void run_erased(Erased fn, void* ctx);
  void worker(int member);
  void call(int member) noexcept;

  // Written by the caller, read by the members (one cache line), and written by the members, read
  // by the caller (another): a line that crosses between cores costs 150-220 ns here.
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // bumped once per job; 32 bits: a futex word
  bool stop_ = false;  // written before the last generation bump
  Erased fn_ = nullptr;
  void* ctx_ = nullptr;
  int size_ = 1;
  alignas(64) std::atomic<int> pending_{0};
  std::atomic<int> sleepers_{0};
  alignas(64) std::mutex error_mutex_;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace windres::sim
