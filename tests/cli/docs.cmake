# Issue 11 item 7: a gyro tilted 1 deg from a 100 deg/s rotation reads 100 cos(1 deg) =
# 99.9848 deg/s (docs/math.md E5), never more.
imualign_cli_test(NAME impact.tilted_axis_reads_the_cosine ARGS impact --misalignment-deg 1,0,0 --rate-dps 100,0,0
  STDOUT "x +100 +99\\.9848 +-0\\.0152305 +-0\\.0152305 +0\n")

# Issue 11 item 5: the version comes from project() in CMakeLists.txt, nowhere else.
imualign_cli_test(NAME version.from_cmake ARGS --version STDOUT "^imualign ${PROJECT_VERSION}\n$")
