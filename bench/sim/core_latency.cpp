// core_latency [CPU_A CPU_B] [ROUND_TRIPS]: the time one cache line takes to go from one CPU to
// another and back, measured by two threads pinned to CPU_A and CPU_B (default 0 and 1) that hand
// a counter to each other ROUND_TRIPS times (default 200,000). The median of 5 trials is printed.
//
// Why it is here: every sphere that two threads of simulate touch in one step moves between
// their cores' caches, so this latency bounds what a second thread can give on a body of a given
// size. On the 2-vCPU VM of bench/README.md it was ~400 ns a round trip (session 10), ten times a
// desktop CPU's. bench/threads/run.py prints it beside its speed-ups.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

long parse(const char* text, const char* what) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0) {
    std::fprintf(stderr, "core_latency: error: %s: expected a non-negative integer, got '%s'\n", what, text);
    std::exit(2);
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::puts("usage: core_latency [CPU_A CPU_B] [ROUND_TRIPS]\n"
              "The round trip of one cache line between two pinned threads (median of 5 trials).");
    return 0;
  }
  if (argc != 1 && argc != 3 && argc != 4) {
    std::fprintf(stderr, "core_latency: error: expected [CPU_A CPU_B] [ROUND_TRIPS], got %d arguments\n", argc - 1);
    return 2;
  }
  const int a = argc >= 3 ? static_cast<int>(parse(argv[1], "CPU_A")) : 0;
  const int b = argc >= 3 ? static_cast<int>(parse(argv[2], "CPU_B")) : 1;
  const long trips = argc == 4 ? std::max(1L, parse(argv[3], "ROUND_TRIPS")) : 200000;
  if (a == b) {  // both threads would spin on one CPU, each hand-over a time slice
    std::fprintf(stderr, "core_latency: error: CPU_A and CPU_B must differ, got %d and %d\n", a, b);
    return 2;
  }

  alignas(64) static std::atomic<long> counter{0};
  std::vector<double> ns;
  for (int trial = 0; trial < 5; ++trial) {
    counter.store(0);
    std::atomic<bool> pinned_b{true};
    std::thread other([&] {
      pinned_b = pin(b);
      for (long k = 0; k < trips; ++k) {  // answers 2k + 1 with 2k + 2
        while (counter.load(std::memory_order_acquire) != 2 * k + 1) {
        }
        counter.store(2 * k + 2, std::memory_order_release);
      }
    });
    if (!pin(a)) {
      std::fprintf(stderr, "core_latency: error: CPU_A: cannot run on cpu %d\n", a);
      std::exit(2);
    }
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < trips; ++k) {
      counter.store(2 * k + 1, std::memory_order_release);
      while (counter.load(std::memory_order_acquire) != 2 * k + 2) {
      }
    }
    const auto stop = std::chrono::steady_clock::now();
    other.join();
    if (!pinned_b) {
      std::fprintf(stderr, "core_latency: error: CPU_B: cannot run on cpu %d\n", b);
      return 2;
    }
    ns.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(trips));
  }
  std::sort(ns.begin(), ns.end());
  std::printf("core-to-core round trip cpu %d <-> cpu %d: %.0f ns (median of 5 trials of %ld; range %.0f-%.0f ns)\n", a,
              b, ns[2], trips, ns.front(), ns.back());
  return 0;
}
