// Reads a kalibr_imu_chain.yaml with OpenCV's FileStorage, as OpenVINS's YamlParser does
// (cv::FileStorage on the file, then the imu0 node's scalars and the matrices as sequences
// of rows), and prints what it read, one "key v v v ..." line each, for
// tests/cli/scripts/consumers_parse_back.py to compare with the calibration.
#include <opencv2/core.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s kalibr_imu_chain.yaml\n", argv[0]);
    return 2;
  }
  try {
    cv::FileStorage fs(argv[1], cv::FileStorage::READ);
    if (!fs.isOpened()) {
      std::fprintf(stderr, "OpenCV could not open %s\n", argv[1]);
      return 1;
    }
    const cv::FileNode imu = fs["imu0"];
    if (imu.empty()) {
      std::fprintf(stderr, "no imu0 node\n");
      return 1;
    }
    // OpenVINS refuses the file unless all of these parse.
    for (const char* key : {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                            "gyroscope_random_walk", "update_rate"}) {
      const cv::FileNode n = imu[key];
      if (n.empty() || !n.isReal()) {
        std::fprintf(stderr, "imu0.%s: missing or not a real number\n", key);
        return 1;
      }
      std::printf("%s %.17g\n", key, static_cast<double>(n));
    }
    std::printf("model %s\n", static_cast<std::string>(imu["model"]).c_str());
    std::printf("rostopic %s\n", static_cast<std::string>(imu["rostopic"]).c_str());
    for (const char* key : {"Tw", "R_IMUtoGYRO", "Ta", "R_IMUtoACC", "Tg", "imualign_R_IMU_global"}) {
      const cv::FileNode m = imu[key];
      if (!m.isSeq() || m.size() != 3) {
        std::fprintf(stderr, "imu0.%s: expected 3 rows\n", key);
        return 1;
      }
      std::printf("%s", key);
      for (int i = 0; i < 3; ++i) {
        if (!m[i].isSeq() || m[i].size() != 3) {
          std::fprintf(stderr, "imu0.%s[%d]: expected 3 numbers\n", key, i);
          return 1;
        }
        for (int j = 0; j < 3; ++j) std::printf(" %.17g", static_cast<double>(m[i][j]));
      }
      std::printf("\n");
    }
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "OpenCV: %s\n", e.what());
    return 1;
  }
  return 0;
}
