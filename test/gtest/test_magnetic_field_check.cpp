// The compass' field judged by its magnitude and dip against the local field learnt while undisturbed.
#include <gtest/gtest.h>

#include <cmath>

#include "wheelchair_localization/chair/magnetic_field_check.h"

using wheelchair_localization::chair::MagneticFieldCheck;
using wheelchair_localization::chair::MagneticFieldCheckOptions;

namespace
{
// A mid-latitude field (50 uT, dip 66 deg) seen by a chair heading `yaw` with roll and pitch.
void bodyField(double yaw, double roll, double pitch, double scale, double extra_down, double field[3])
{
  const double dip = 66.0 * M_PI / 180.0, total = 50e-6 * scale;
  // World (ENU): north and down components, plus an extra downward field.
  const double world[3] = { 0.0, total * std::cos(dip), -total * std::sin(dip) - extra_down };
  // body = R^T world with R = Rz(yaw) Ry(pitch) Rx(roll).
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double r[3][3] = { { cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr },
                           { sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr },
                           { -sp, cp * sr, cp * cr } };
  for (int i = 0; i < 3; ++i)
  {
    field[i] = r[0][i] * world[0] + r[1][i] * world[1] + r[2][i] * world[2];
  }
}
}  // namespace

TEST(MagneticFieldCheck, TurningAndTiltingInAnUndisturbedFieldIsNotADisturbance)
{
  MagneticFieldCheck check{ MagneticFieldCheckOptions() };
  double field[3];
  for (int i = 0; i < 6000; ++i)  // 60 s at 100 Hz: turning, on a 1:12 ramp and a cross-slope
  {
    const double t = 0.01 * i;
    bodyField(0.5 * t, 0.05 * std::sin(0.3 * t), 0.083 * std::cos(0.2 * t), 1.0, 0.0, field);
    check.add(t, field, 0.05 * std::sin(0.3 * t), 0.083 * std::cos(0.2 * t), true);
    ASSERT_FALSE(check.disturbed()) << "at " << t << " s";
  }
  EXPECT_TRUE(check.learnt());
  EXPECT_NEAR(check.referenceMagnitude(), 50e-6, 1e-9);
  EXPECT_NEAR(check.referenceDip(), 66.0 * M_PI / 180.0, 1e-6);
  EXPECT_EQ(check.disturbances(), 0u);
}

TEST(MagneticFieldCheck, SteelThatChangesTheMagnitudeOrTheDipIsFlaggedAndNotLearnt)
{
  MagneticFieldCheck check{ MagneticFieldCheckOptions() };
  double field[3];
  double t = 0.0;
  const auto run = [&](double seconds, double scale, double extra_down) {
    for (int i = 0; i < static_cast<int>(seconds * 100); ++i, t += 0.01)
    {
      bodyField(0.2 * t, 0.0, 0.0, scale, extra_down, field);
      check.add(t, field, 0.0, 0.0, true);
    }
  };
  run(10.0, 1.0, 0.0);
  EXPECT_FALSE(check.disturbed());
  run(5.0, 1.08, 0.0);  // 8% stronger near a radiator, for as long as the reference takes to learn
  EXPECT_TRUE(check.disturbed());
  EXPECT_NEAR(check.referenceMagnitude(), 50e-6, 1e-9);  // not learnt
  run(2.0, 1.0, 0.0);
  EXPECT_FALSE(check.disturbed());
  run(2.0, 1.0, 6e-6);  // a vertical pull: the dip steepens by some 3.5 deg, the magnitude by 5%
  EXPECT_TRUE(check.disturbed());
  EXPECT_EQ(check.disturbances(), 2u);
}

TEST(MagneticFieldCheck, NothingIsJudgedBeforeAnUndisturbedFieldWasSeenOrFromADeadSensor)
{
  MagneticFieldCheck check{ MagneticFieldCheckOptions() };
  double field[3];
  bodyField(0.0, 0.0, 0.0, 1.0, 0.0, field);
  for (int i = 0; i < 1000; ++i)
  {
    check.add(0.01 * i, field, 0.0, 0.0, false);  // the compass not trusted: nothing learnt
  }
  EXPECT_FALSE(check.learnt());
  bodyField(0.0, 0.0, 0.0, 2.0, 0.0, field);
  check.add(10.0, field, 0.0, 0.0, true);
  EXPECT_FALSE(check.disturbed());
  const double dead[3] = { 0.0, 0.0, 0.0 };
  check.add(10.01, dead, 0.0, 0.0, true);
  const double broken[3] = { std::nan(""), 0.0, 0.0 };
  check.add(10.02, broken, 0.0, 0.0, true);
  EXPECT_NEAR(check.referenceMagnitude(), 100e-6, 1e-12);
}
