#include "pipeline/core/error.h"

#include <gtest/gtest.h>

namespace msk {

TEST(Error, InputErrorNamesFileFieldAndExpectation) {
  InputError e("paper.json", "/cmc/kp", "expected a number >= 0, got -1");
  EXPECT_STREQ(e.what(), "paper.json: /cmc/kp: expected a number >= 0, got -1");
  EXPECT_EQ(e.exit_code(), ExitCode::kBadInput);
  EXPECT_EQ(e.file(), "paper.json");
  EXPECT_EQ(e.field(), "/cmc/kp");
}

TEST(Error, ExitCodesFollowDesign) {
  EXPECT_EQ(static_cast<int>(NumericalError("x").exit_code()), 3);
  EXPECT_EQ(static_cast<int>(InternalError("x").exit_code()), 1);
  EXPECT_EQ(static_cast<int>(InputError("x").exit_code()), 2);
}

TEST(Error, DemandThrowsInternalError) {
  EXPECT_THROW(MSK_DEMAND(1 + 1 == 3, "arithmetic"), InternalError);
  EXPECT_NO_THROW(MSK_DEMAND(1 + 1 == 2, "arithmetic"));
}

}  // namespace msk
