#include "out.h"
int use(void);
int use(void) { return IMUALIGN_IMU_HAS_GYRO; }
