// What sharing a simulation step between threads costs on this machine: the latency of handing a
// cache line from one core to another, and per round of `work` square roots split between two
// threads, the core's WorkerTeam (windres/parallel.hpp) running one job per round (a fork-join:
// the job's start and end) and one job whose members meet once per round (the simulator's way),
// side by side with one thread.
//
//   cmake -S . -B build/bench -G Ninja -DWINDRES_BENCH=ON -DWINDRES_PYTHON=OFF && cmake --build build/bench
//   build/bench/bench_worker_team
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "windres/parallel.hpp"

using windres::WorkerTeam;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Two threads pass a counter back and forth: one round trip is two cache-line transfers.
double ping_pong_ns(int rounds) {
  alignas(64) std::atomic<int> ball{0};
  std::thread other([&] {
    for (int i = 0; i < rounds; ++i) {
      while (ball.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      ball.store(2 * i + 2, std::memory_order_release);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < rounds; ++i) {
    ball.store(2 * i + 1, std::memory_order_release);
    while (ball.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const double s = seconds_since(t0);
  other.join();
  return s / rounds * 1e9;
}

// Microseconds per team.run of a job of `work` square roots split between the members.
double team_run_us(int members, int work, int runs) {
  WorkerTeam team(members);
  std::vector<double> sink(16 * members, 1.0);  // one cache line per member
  auto job = [&](int m) {
    double s = sink[16 * m];
    const int share = work / team.size();
    for (int i = 0; i < share; ++i) s = std::sqrt(s + i);
    sink[16 * m] = s;
  };
  team.run(job);  // start the threads
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < runs; ++r) team.run(job);
  return seconds_since(t0) / runs * 1e6;
}

// Microseconds per round of the same work in one job whose members meet after every round.
double team_meet_us(int members, int work, int runs) {
  WorkerTeam team(members);
  std::vector<double> sink(16 * members, 1.0);
  auto rounds = [&](int m) {
    double s = sink[16 * m];
    const int share = work / team.size();
    for (int r = 0; r < runs; ++r) {
      for (int i = 0; i < share; ++i) s = std::sqrt(s + i);
      if (!team.meet(m)) return;
    }
    sink[16 * m] = s;
  };
  auto start = [](int) {};
  team.run(start);  // start the threads
  const auto t0 = std::chrono::steady_clock::now();
  team.run(rounds);
  return seconds_since(t0) / runs * 1e6;
}

}  // namespace

int main() {
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  std::printf("hardware threads: %d\n", hw);
  if (hw < 2) {
    std::printf("one hardware thread: nothing to share\n");
    return 0;
  }
  double best = 1e300;
  for (int k = 0; k < 5; ++k) best = std::min(best, ping_pong_ns(200000));
  std::printf("cache-line round trip between two threads: %.0f ns (best of 5)\n", best);
  std::printf("microseconds per round, best of 3 taken in turns\n");
  std::printf("%15s %9s %12s %9s %13s %9s\n", "sqrt per round", "1 thread", "2, job each", "speed-up", "2, meetings",
              "speed-up");
  for (int work : {0, 1000, 5000, 20000, 100000}) {
    const int runs = work == 0 ? 200000 : std::max(200, 20000000 / (work + 1000));
    double one = 1e300, two = 1e300, met = 1e300;
    for (int k = 0; k < 3; ++k) {
      one = std::min(one, team_run_us(1, work, runs));
      two = std::min(two, team_run_us(2, work, runs));
      met = std::min(met, team_meet_us(2, work, runs));
    }
    std::printf("%15d %9.3f %12.3f %8.2fx %13.3f %8.2fx\n", work, one, two, one / two, met, one / met);
  }
  return 0;
}
