// Compiled as C++17 with -fno-exceptions -fno-rtti (tests/CMakeLists.txt), as firmware
// would: the one translation unit that emits the C functions of the runtime header, plus
// the template instantiations the test calls through plain functions.
#define IMUALIGN_RUNTIME_IMPLEMENTATION
#include "imualign/runtime/correct.hpp"

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "this file must be compiled with -fno-exceptions -fno-rtti"
#endif

extern "C" void firmware_correct_template_f(const float A[9], const float bias[3], const float raw[3], float out[3]) {
  imualign::runtime::Calibration<float> cal{};
  for (int i = 0; i < 9; ++i) cal.A[i / 3][i % 3] = A[i];
  for (int i = 0; i < 3; ++i) cal.bias[i] = bias[i];
  const imualign::runtime::Vector3<float> c = imualign::runtime::correct(cal, imualign::runtime::Vector3<float>{{raw[0], raw[1], raw[2]}});
  for (int i = 0; i < 3; ++i) out[i] = c[i];
}

extern "C" void firmware_correct_buffer_d(const double A[9], const double bias[3], double* xyz, unsigned long count) {
  imualign::runtime::Calibration<double> cal{};
  for (int i = 0; i < 9; ++i) cal.A[i / 3][i % 3] = A[i];
  for (int i = 0; i < 3; ++i) cal.bias[i] = bias[i];
  imualign::runtime::correct_buffer(cal, xyz, count);
}

// A compile-time check: the correction is constexpr.
static_assert(imualign::runtime::correct(imualign::runtime::Calibration<double>{{{2, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {1, 0, 0}},
                                         imualign::runtime::Vector3<double>{{3, 4, 5}})[0] == 4.0);

// The whole-IMU correction through the template, built as firmware would be.
extern "C" void firmware_correct_imu_template_d(const double gyro_A[9], const double gyro_bias[3], const double accel_A[9],
                                                const double accel_bias[3], const double K_ga[9], int has_gyro, int has_accel,
                                                const double gyro[3], const double accel[3], double gyro_out[3],
                                                double accel_out[3]) {
  imualign::runtime::ImuCalibration<double> cal{};
  for (int i = 0; i < 9; ++i) {
    cal.gyro.A[i / 3][i % 3] = gyro_A[i];
    cal.accel.A[i / 3][i % 3] = accel_A[i];
    cal.K_ga[i / 3][i % 3] = K_ga[i];
  }
  for (int i = 0; i < 3; ++i) {
    cal.gyro.bias[i] = gyro_bias[i];
    cal.accel.bias[i] = accel_bias[i];
  }
  cal.has_gyro = has_gyro;
  cal.has_accel = has_accel;
  imualign::runtime::correct_imu(cal, gyro, accel, gyro_out, accel_out);
}
