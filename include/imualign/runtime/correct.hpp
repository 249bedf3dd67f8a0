#pragma once
// Firmware-side correction of a gyro (or any 3-axis sensor) triad, header-only:
//
//   corrected = A * (raw - bias)        (docs/math.md E15; A = M^-1 from `imualign calibrate`)
//
// C++17, no heap, no exceptions, no RTTI, no Eigen, no <cmath>: it builds with
// -fno-exceptions -fno-rtti for a microcontroller. Templated on the scalar (float or
// double). `raw` and `bias` must share one unit (deg/s, rad/s or LSB: whatever the
// generated header of `imualign export --format c-header` states); A is dimensionless.
//
// The same file is a C header: from C (or from C++ wanting C linkage) use the
// imualign_correct_f / imualign_correct_d functions declared at the end. They are defined
// in the one translation unit that defines IMUALIGN_RUNTIME_IMPLEMENTATION before
// including this header (compiled as C++).
#ifdef __cplusplus
#include <cstddef>

namespace imualign::runtime {

template <typename T>
struct Calibration {
  T A[3][3];  // correction matrix, row-major, dimensionless
  T bias[3];  // in the unit of the raw samples
};

template <typename T>
struct Vector3 {
  T v[3];
  constexpr T operator[](std::size_t i) const noexcept { return v[i]; }
};

// corrected = A (raw - bias).
template <typename T>
constexpr Vector3<T> correct(const Calibration<T>& cal, const Vector3<T>& raw) noexcept {
  const T d0 = raw.v[0] - cal.bias[0];
  const T d1 = raw.v[1] - cal.bias[1];
  const T d2 = raw.v[2] - cal.bias[2];
  Vector3<T> out{};
  for (std::size_t i = 0; i < 3; ++i) out.v[i] = cal.A[i][0] * d0 + cal.A[i][1] * d1 + cal.A[i][2] * d2;
  return out;
}

// Pointer form for sample buffers: out may alias raw.
template <typename T>
constexpr void correct(const Calibration<T>& cal, const T* raw, T* out) noexcept {
  const Vector3<T> r{{raw[0], raw[1], raw[2]}};
  const Vector3<T> c = correct(cal, r);
  out[0] = c.v[0];
  out[1] = c.v[1];
  out[2] = c.v[2];
}

// Corrects `count` interleaved samples x0 y0 z0 x1 y1 z1 ... in place.
template <typename T>
constexpr void correct_buffer(const Calibration<T>& cal, T* xyz, std::size_t count) noexcept {
  for (std::size_t k = 0; k < count; ++k) correct(cal, xyz + 3 * k, xyz + 3 * k);
}

}  // namespace imualign::runtime
#endif

/* ---- C interface ------------------------------------------------------------------ */
#ifdef __cplusplus
extern "C" {
#endif

typedef struct imualign_calibration_f {
  float A[3][3];  /* correction matrix, row-major, dimensionless */
  float bias[3];  /* in the unit of the raw samples */
} imualign_calibration_f;

typedef struct imualign_calibration_d {
  double A[3][3];
  double bias[3];
} imualign_calibration_d;

/* out = A (raw - bias); out may alias raw. */
void imualign_correct_f(const imualign_calibration_f* cal, const float raw[3], float out[3]);
void imualign_correct_d(const imualign_calibration_d* cal, const double raw[3], double out[3]);

#ifdef __cplusplus
}  /* extern "C" */
#endif

#if defined(__cplusplus) && defined(IMUALIGN_RUNTIME_IMPLEMENTATION)
namespace imualign::runtime::detail {
template <typename T, typename C>
constexpr Calibration<T> from_c(const C& c) noexcept {
  Calibration<T> cal{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cal.A[i][j] = c.A[i][j];
    cal.bias[i] = c.bias[i];
  }
  return cal;
}
}  // namespace imualign::runtime::detail

extern "C" void imualign_correct_f(const imualign_calibration_f* cal, const float raw[3], float out[3]) {
  imualign::runtime::correct(imualign::runtime::detail::from_c<float>(*cal), raw, out);
}
extern "C" void imualign_correct_d(const imualign_calibration_d* cal, const double raw[3], double out[3]) {
  imualign::runtime::correct(imualign::runtime::detail::from_c<double>(*cal), raw, out);
}
#endif
