#include "runners/parallel_units.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>

#include "pipeline/core/error.h"

namespace msk::runners {
namespace {

std::map<std::string, double> RunAll(int threads, const std::set<std::string>& done) {
  std::vector<std::string> units;
  for (int i = 0; i < 40; ++i) units.push_back("u" + std::to_string(i));
  std::map<std::string, double> stored;
  RunUnits<double>(
      units, done, threads,
      [](const std::string& u) {
        double x = static_cast<double>(std::hash<std::string>{}(u) % 1000);
        for (int k = 0; k < 20000; ++k) x = std::sin(x) + 1.0;  // unit-local work
        return x;
      },
      [&](const std::string& u, double&& r) { stored[u] = r; }, Progress::Silent());
  return stored;
}

TEST(RunUnits, SameResultsAtAnyThreadCount) {
  const auto one = RunAll(1, {}), two = RunAll(2, {}), four = RunAll(4, {});
  EXPECT_EQ(one.size(), 40u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, four);
}

TEST(RunUnits, SkipsDoneUnits) {
  const auto r = RunAll(2, {"u3", "u7"});
  EXPECT_EQ(r.size(), 38u);
  EXPECT_FALSE(r.count("u3"));
}

TEST(RunUnits, FirstFailureIsRethrownAndEarlierUnitsAreKept) {
  std::vector<std::string> units = {"a", "b", "bad", "c"};
  std::vector<std::string> stored;
  EXPECT_THROW(RunUnits<int>(
                   units, {}, 1,
                   [](const std::string& u) {
                     if (u == "bad") throw NumericalError("diverged");
                     return 1;
                   },
                   [&](const std::string& u, int&&) { stored.push_back(u); }, Progress::Silent()),
               NumericalError);
  EXPECT_EQ(stored, (std::vector<std::string>{"a", "b"}));
}

TEST(Shard, Parse) {
  EXPECT_EQ(ParseShard("1/4").index, 1);
  EXPECT_EQ(ParseShard("1/4").count, 4);
  EXPECT_TRUE(ParseShard("1/4").owns(5));
  EXPECT_FALSE(ParseShard("1/4").owns(6));
  for (const char* bad : {"4/4", "-1/2", "1", "a/b", "1/0", "1/2x"}) EXPECT_THROW(ParseShard(bad), InputError) << bad;
}

}  // namespace
}  // namespace msk::runners
