// Stillness from the wheel encoders.
#include <gtest/gtest.h>

#include "wheelchair_localization/chair/zero_velocity_detector.h"

using namespace wheelchair_localization;

TEST(ZeroVelocityDetector, StillOnlyAfterAWholeWindowOfNoMotion)
{
  chair::ZeroVelocityDetector detector(0.5, 0.005, 0.003);
  EXPECT_FALSE(detector.update(0.0, 0.0, 0.0));
  EXPECT_FALSE(detector.update(0.4, 0.001, 0.0));
  EXPECT_TRUE(detector.update(0.5, 0.0, 0.001));
  EXPECT_FALSE(detector.update(0.6, 0.2, 0.0));  // moving again
  EXPECT_FALSE(detector.update(0.7, 0.0, 0.0));
  EXPECT_TRUE(detector.update(1.2, 0.0, 0.0));
}
