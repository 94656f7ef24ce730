/// @file
/// libFuzzer target of the mlp estimator's weights file (estimators/mlp.hpp): bad input must end in
/// InputError; a file that reads predicts without crashing, and is checked against the estimator's
/// inputs as make_estimator would.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "estimators/mlp.hpp"
#include "estimators/mlp_mass.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const wb::Mlp mlp = wb::Mlp::read(in, "fuzz.txt");
    (void)mlp.predict(Eigen::VectorXd::Zero(mlp.inputs()));
    wb::check_mlp_mass_weights(mlp, "fuzz.txt");
  } catch (const wb::InputError&) {
  }
  return 0;
}
