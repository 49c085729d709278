// state_layout [BONDS] [WORK] [REPEATS]: what the bond state's memory layout costs the bond kernel,
// without the kernel. Per group of four bonds (one AVX2 vector) it reads the 29 columns the kernel
// reads, does WORK rounds of eight independent multiply-adds on them (the kernel's compute is
// throughput-bound like this, not a chain of latencies), and writes 17 columns back, as the kernel
// does, over BONDS bonds (default 10^6). Layouts:
//   arrays      one array per column, each page-aligned (what std::vector gives a large column:
//               every bond's 29 entries then fall in one set of the L1)
//   arrays+64   the same with column c offset by c cache lines
//   tiles of T  the 29 columns of T consecutive bonds contiguous (T doubles per column), the tiles
//               in bond order: BondState's layout for T = kBondTile = 8
// Prints ns per bond (the best of 3 timings of REPEATS sweeps each). bench/README.md, session 11:
// at 10^6 bonds and WORK 16, page-aligned arrays 22 ns, tiles of 8 12 ns (11 at 3·10^4 bonds),
// tiles of 16 and 32 17 ns, tiles of 128 27 ns; the kernel followed (its 10^6-bond step 43.1–43.7
// → 37.5–37.9 ms with tiles of 8).
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

namespace {

constexpr int kRead = 29, kWritten = 17;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// One vector of four bonds: loads, WORK rounds, stores; returns a lane so nothing is dead.
__attribute__((target("avx2"), always_inline)) inline double group(double* const* column, std::size_t stride, int work) {
  __m256d v[kRead];
  __m256d s = _mm256_setzero_pd();
  for (int c = 0; c < kRead; ++c) {
    v[c] = _mm256_loadu_pd(column[0] + c * stride);
    s = _mm256_add_pd(s, v[c]);
  }
  __m256d a[8];
  for (int q = 0; q < 8; ++q) a[q] = _mm256_add_pd(s, v[q]);
  const __m256d k = _mm256_set1_pd(0.999999);
  for (int i = 0; i < work; ++i)
    for (int q = 0; q < 8; ++q) a[q] = _mm256_mul_pd(_mm256_add_pd(a[q], v[q + 8]), k);
  for (int q = 0; q < 8; ++q) s = _mm256_add_pd(s, a[q]);
  for (int c = 0; c < kWritten; ++c) _mm256_storeu_pd(column[0] + c * stride, _mm256_add_pd(v[c], s));
  return _mm256_cvtsd_f64(s);
}

/// Columns as arrays: column c of bond k at cols[c] + k.
__attribute__((target("avx2"), noinline)) double sweep_arrays(const std::vector<double*>& cols, std::size_t n, int work) {
  double acc = 0;
  const std::size_t stride = static_cast<std::size_t>(cols[1] - cols[0]);  // the columns are equally spaced
  for (std::size_t k = 0; k < n; k += 4) {
    double* base = cols[0] + k;
    acc += group(&base, stride, work);
  }
  return acc;
}

/// Tiles of T bonds: column c of bond k at store + (k / T) · 29 T + c T + k % T.
template <std::size_t T>
__attribute__((target("avx2"), noinline)) double sweep_tiles(double* store, std::size_t n, int work) {
  double acc = 0;
  for (std::size_t k = 0; k < n; k += 4) {
    double* base = store + (k / T) * kRead * T + k % T;
    acc += group(&base, T, work);
  }
  return acc;
}

long parse(const char* text, const char* what, long fallback) {
  if (!text) return fallback;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (*end != '\0' || v < 0) {
    std::fprintf(stderr, "state_layout: error: %s must be a non-negative integer, got '%s'\n", what, text);
    std::exit(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("usage: state_layout [BONDS (10^6)] [WORK (16)] [REPEATS (10)]\n");
    return 0;
  }
  if (!__builtin_cpu_supports("avx2")) {
    std::fprintf(stderr, "state_layout: error: this CPU has no AVX2\n");
    return 2;
  }
  const auto bonds = static_cast<std::size_t>(parse(argc > 1 ? argv[1] : nullptr, "BONDS", 1000000));
  const int work = static_cast<int>(parse(argc > 2 ? argv[2] : nullptr, "WORK", 16));
  const int repeats = std::max(1, static_cast<int>(parse(argc > 3 ? argv[3] : nullptr, "REPEATS", 10)));
  const std::size_t n = std::max<std::size_t>(128, (bonds + 127) / 128 * 128);

  // One allocation for every layout: kRead columns of n doubles, page-aligned, plus a page of slack.
  const std::size_t page = 4096, column_bytes = (n * sizeof(double) + page - 1) / page * page;
  auto* raw = static_cast<double*>(::operator new(kRead * (column_bytes + page), std::align_val_t{page}));
  std::memset(raw, 0, kRead * (column_bytes + page));
  // arrays: equal spacing of column_bytes + page (a multiple of the page), so every column starts
  // on the same offset in its page; arrays+64: spacing one line more.
  std::vector<double*> aligned(kRead), staggered(kRead);
  for (int q = 0; q < kRead; ++q) {
    aligned[q] = raw + q * (column_bytes + page) / sizeof(double);
    staggered[q] = raw + q * (column_bytes + page + 64) / sizeof(double);
  }

  double sink = 0;
  auto time = [&](const char* name, auto sweep) {
    sink += sweep();
    double best = 1e30;
    for (int t = 0; t < 3; ++t) {
      const double t0 = now();
      for (int r = 0; r < repeats; ++r) sink += sweep();
      best = std::min(best, (now() - t0) / repeats / static_cast<double>(n) * 1e9);
    }
    std::printf("%-12s %7.2f ns per bond\n", name, best);
  };
  std::printf("%zu bonds, %d columns read, %d written, WORK %d, %d sweeps per timing\n", n, kRead, kWritten, work,
              repeats);
  time("arrays", [&] { return sweep_arrays(aligned, n, work); });
  time("arrays+64", [&] { return sweep_arrays(staggered, n, work); });
  time("tiles of 8", [&] { return sweep_tiles<8>(raw, n, work); });
  time("tiles of 16", [&] { return sweep_tiles<16>(raw, n, work); });
  time("tiles of 32", [&] { return sweep_tiles<32>(raw, n, work); });
  time("tiles of 128", [&] { return sweep_tiles<128>(raw, n, work); });
  ::operator delete(raw, std::align_val_t{page});
  return sink == 1.2345 ? 1 : 0;
}
