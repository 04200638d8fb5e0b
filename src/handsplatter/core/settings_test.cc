#include "handsplatter/core/settings.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string_view>

#include "handsplatter/core/describe.h"

namespace hs {
namespace {

enum class Colour { kRed, kBlue };
std::string_view colour_name(Colour c) { return c == Colour::kRed ? "red" : "blue"; }
std::optional<Colour> colour_from_name(std::string_view n) {
  if (n == "red") return Colour::kRed;
  if (n == "blue") return Colour::kBlue;
  return std::nullopt;
}
HS_DESCRIBE_ENUM(Colour, colour_name, colour_from_name)

struct Step {
  int count = 2;
  double share = 0.5;
};
HS_DESCRIBE(Step, count, share)

struct Options {
  int iterations = 10;
  std::uint8_t level = 3;
  double rate = 0.1;
  bool on = false;
  std::string name = "a";
  Colour colour = Colour::kRed;
  std::optional<double> limit;
  std::vector<Step> steps = {Step{}, Step{}};
};
HS_DESCRIBE(Options, iterations, level, rate, on, name, colour, limit, steps)

TEST(Settings, EveryKindOfMemberBySettingItsPath) {
  Options o;
  set_options(o, {"iterations=12", "rate=3", "on=true", "name=b c", "colour=blue", "limit=2.5",
                  "steps.1.count=7", "level=200"});
  EXPECT_EQ(o.iterations, 12);
  EXPECT_DOUBLE_EQ(o.rate, 3.0);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.name, "b c");
  EXPECT_EQ(o.colour, Colour::kBlue);
  EXPECT_EQ(o.limit, 2.5);
  EXPECT_EQ(o.steps[1].count, 7);
  EXPECT_EQ(o.steps[0].count, 2);
  EXPECT_EQ(o.level, 200);
  set_options(o, {"limit=null"});
  EXPECT_FALSE(o.limit);
  const std::string listed = list_settings(nlohmann::json(Options{}));
  EXPECT_NE(listed.find("colour = \"red\"\n"), std::string::npos) << listed;
  EXPECT_NE(listed.find("steps.1.share = 0.5\n"), std::string::npos) << listed;
  EXPECT_NE(listed.find("limit = null\n"), std::string::npos) << listed;
}

TEST(Settings, BadSettingsAreUsageErrorsAndChangeNothing) {
  for (const char* bad : {"iterations", "=3", "iteration=3", "steps.2.count=1", "iterations=many",
                          "iterations=2.5", "on=1", "colour=green", "level=300", "level=-1",
                          "steps=3", "steps.0=1"}) {
    Options o;
    try {
      set_options(o, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(e.where().find(bad), std::string::npos) << bad << ": " << e.what();
    }
    EXPECT_EQ(nlohmann::json(o), nlohmann::json(Options{})) << bad;
  }
}

}  // namespace
}  // namespace hs
