#include "estimators/estimator_parameters.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

namespace {
using Catch::Matchers::Contains;
}  // namespace

TEST_CASE("estimator parameters: each kind checks its value and says what it expects", "[estimator_registry]") {
  const auto number = wb::ParameterSpec::number("lambda", 0.995, 0.9, 1.0, "forgetting factor [-]");
  CHECK(number.check(0.95).empty());
  CHECK_THAT(number.check(1.5), Contains("lambda = 1.5 is outside [0.9, 1]"));
  CHECK_THAT(number.check(std::nan("")), Contains("outside"));
  CHECK_THAT(number.check(std::vector<double>{0.95}), Contains("lambda must be a number"));
  const auto whole = wb::ParameterSpec::integer("count", 15, 1, 100, "estimates [-]");
  CHECK(whole.check(15.0).empty());
  CHECK_THAT(whole.check(2.5), Contains("count = 2.5 must be a whole number in [1, 100]"));
  const auto array = wb::ParameterSpec::numbers("weights", {1.0, 2.0}, -10.0, 10.0, 2, 3, "weights [-]");
  CHECK(array.check(std::vector<double>{1.0, 2.0, 3.0}).empty());
  CHECK_THAT(array.check(std::vector<double>{1.0}), Contains("weights holds 1 numbers; expected 2 to 3"));
  CHECK_THAT(array.check(std::vector<double>{1.0, 20.0}), Contains("weights[1] = 20 is outside [-10, 10]"));
  const auto file = wb::ParameterSpec::path("weights_file", "", "weights [-]");
  CHECK(file.check(std::string("/tmp/w.json")).empty());
  CHECK_THAT(file.check(1.0), Contains("weights_file must be a file path"));
}

TEST_CASE("estimator parameters: defaults fill every key, typed getters read them", "[estimator_registry]") {
  const std::vector<wb::ParameterSpec> specs = {wb::ParameterSpec::number("lambda", 0.995, 0.9, 1.0, "forgetting [-]"),
                                                wb::ParameterSpec::integer("count", 15, 1, 100, "estimates [-]"),
                                                wb::ParameterSpec::numbers("w", {1.0, 2.0}, -10.0, 10.0, 2, 3, "weights [-]"),
                                                wb::ParameterSpec::path("file", "", "weights file")};
  wb::EstimatorParameters p = wb::EstimatorParameters::defaults(specs);
  CHECK(p.values().size() == 4);
  CHECK(p.number("lambda") == 0.995);
  CHECK(p.integer("count") == 15);
  CHECK(p.numbers("w") == std::vector<double>{1.0, 2.0});
  CHECK(p.path("file").empty());
  p.set("lambda", 0.99);
  CHECK(p.number("lambda") == 0.99);
  CHECK(p.contains("file"));
  CHECK_FALSE(p.contains("other"));
  CHECK_THROWS_AS(p.number("other"), wb::InternalError);
  CHECK_THROWS_AS(p.path("lambda"), wb::InternalError);  // a number, not a path
}
