// Compiled as an estimator's source (WB_ESTIMATOR_SIDE) by the test information_boundary_is_a_wall:
// it must not compile, because it reaches for the truth.
#include "plant/longitudinal_plant.hpp"

double peek(const wb::TruthSample& truth) { return truth.mass_kg; }
