#pragma once
// Internal: 4-wide double vectors (vector extensions and __builtin_shufflevector, which GCC >= 12
// and Clang both have; the compiler maps them to
// AVX2, SSE2 or scalar code) and the few lane operations the kernels need.
#include <cstring>

// The helpers below are always inlined into the kernels, so the ABI of passing 32-byte vectors
// by value between separately compiled functions (what -Wpsabi warns about) never arises.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace imualign::noise::detail {

typedef double v4d __attribute__((vector_size(32)));

// Unaligned load of a vector type V from consecutive doubles.
template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline v4d load4(const double* p) { return load<v4d>(p); }
[[gnu::always_inline]] inline void store4(double* p, v4d v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline v4d splat(double s) { return v4d{s, s, s, s}; }
[[gnu::always_inline]] inline double hsum(v4d v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// Inclusive prefix sum of the four lanes: {a, a+b, a+b+c, a+b+c+d}.
[[gnu::always_inline]] inline v4d prefix4(v4d v) {
  const v4d zero = {0, 0, 0, 0};
  v = v + __builtin_shufflevector(v, zero, 4, 0, 1, 2);
  v = v + __builtin_shufflevector(v, zero, 4, 5, 0, 1);
  return v;
}
[[gnu::always_inline]] inline v4d broadcast_last(v4d v) { return __builtin_shufflevector(v, v, 3, 3, 3, 3); }

// 8-wide versions for the MDEV scan (one AVX-512 register, two AVX2 registers otherwise).
typedef double v8d __attribute__((vector_size(64)));
[[gnu::always_inline]] inline v8d load8(const double* p) { return load<v8d>(p); }
[[gnu::always_inline]] inline v8d splat8(double s) { return v8d{s, s, s, s, s, s, s, s}; }
// Exclusive prefix {0, a, a+b, ...} and the lane total, in three shift-and-add steps.
[[gnu::always_inline]] inline v8d exclusive_prefix8(v8d v, v8d& total) {
  const v8d zero = splat8(0.0);
  v8d p = v + __builtin_shufflevector(v, zero, 8, 0, 1, 2, 3, 4, 5, 6);
  p = p + __builtin_shufflevector(p, zero, 8, 9, 0, 1, 2, 3, 4, 5);
  p = p + __builtin_shufflevector(p, zero, 8, 9, 10, 11, 0, 1, 2, 3);
  total = __builtin_shufflevector(p, p, 7, 7, 7, 7, 7, 7, 7, 7);
  return __builtin_shufflevector(p, zero, 8, 0, 1, 2, 3, 4, 5, 6);
}

}  // namespace imualign::noise::detail

// Kernels are compiled twice on x86-64 (AVX2+FMA and baseline) and picked at load time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define IMUALIGN_NOISE_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#define IMUALIGN_NOISE_KERNEL_WIDE __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define IMUALIGN_NOISE_KERNEL
#define IMUALIGN_NOISE_KERNEL_WIDE
#endif
