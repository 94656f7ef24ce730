#include "core/error.hpp"

#include <catch2/catch.hpp>
#include <string>

namespace wb {

TEST_CASE("format_location writes the parts that are known", "[error]") {
  CHECK(format_location({}) == "");
  CHECK(format_location({"road.toml", 0, 0, ""}) == "road.toml: ");
  CHECK(format_location({"road.toml", 3, 0, ""}) == "road.toml:3: ");
  CHECK(format_location({"road.toml", 3, 7, ""}) == "road.toml:3:7: ");
  CHECK(format_location({"road.toml", 3, 7, "road.grade_pct"}) == "road.toml:3:7: key 'road.grade_pct': ");
  CHECK(format_location({"", 0, 0, "road.grade_pct"}) == "key 'road.grade_pct': ");
  CHECK(format_location({"road.toml", 0, 7, ""}) == "road.toml: ");  // a column without a line means nothing
}

TEST_CASE("InputError prefixes its location and keeps it", "[error]") {
  const InputError plain("bad argument");
  CHECK(std::string(plain.what()) == "bad argument");
  CHECK(plain.where().file.empty());

  const InputError located(SourceLocation{"cycle.csv", 12, 1, ""}, "t_s does not increase");
  CHECK(std::string(located.what()) == "cycle.csv:12:1: t_s does not increase");
  CHECK(located.where().file == "cycle.csv");
  CHECK(located.where().line == 12);
  CHECK(located.where().column == 1);
}

TEST_CASE("WB_CHECK throws InternalError with the condition, file and line", "[error]") {
  // WB_CHECK is a statement, so each use is wrapped in a lambda.
  const auto holds = [] { WB_CHECK(1 + 1 == 2, "arithmetic"); };
  CHECK_NOTHROW(holds());
  const auto fails = [](int gear) { WB_CHECK(gear <= 6, "no such gear"); };
  CHECK_THROWS_AS(fails(9), InternalError);
  CHECK_THROWS_WITH(fails(9), Catch::Contains("gear <= 6") && Catch::Contains("no such gear") &&
                                 Catch::Contains("error_test.cpp:"));
}

}  // namespace wb
