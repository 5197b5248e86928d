#include "server/config/pose_text.h"

#include <gtest/gtest.h>

namespace conav::config {
namespace {

TEST(PoseTextTest, ParsesThreeNumbers) {
  EXPECT_EQ(parse_pose_text("1,5,0"), (geometry::Pose2{1, 5, 0}));
  EXPECT_EQ(parse_pose_text("-1.5,2e-1,3.14"), (geometry::Pose2{-1.5, 0.2, 3.14}));
}

TEST(PoseTextTest, RejectsEverythingElse) {
  for (const char* bad :
       {"", "1,2", "1,2,3,4", "1,,3", "a,b,c", "1,2,3,", "1 2 3", "nan,1,2", "inf,1,2", "1,2,3x"}) {
    EXPECT_THROW(parse_pose_text(bad), std::invalid_argument) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace conav::config
