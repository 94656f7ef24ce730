#include "estimators/update_gate.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

using wb::UpdateGate;

TEST_CASE("UpdateGate: construction and invalid options", "[update_gate]") {
  const UpdateGate gate(UpdateGate::Options{});
  CHECK(gate.options().hold_s == 1.0);
  CHECK(gate.options().settle_s == 2.0);
  CHECK_FALSE(gate.conditions_holding());
  CHECK_THROWS_AS(UpdateGate(UpdateGate::Options{-1.0, 1.0}), wb::InputError);
  CHECK_THROWS_AS(UpdateGate(UpdateGate::Options{1.0, std::nan("")}), wb::InputError);
}

TEST_CASE("UpdateGate: settle, hold and close", "[update_gate]") {
  UpdateGate gate(UpdateGate::Options{/* hold_s = */ 1.0, /* settle_s = */ 2.0});
  CHECK_FALSE(gate.evaluate(10.0, true));  // opens at 10.0
  CHECK_FALSE(gate.evaluate(11.9, true));
  CHECK(gate.evaluate(12.0, true));
  CHECK_FALSE(gate.evaluate(12.1, false));  // conditions broken: settle restarts
  CHECK_FALSE(gate.evaluate(12.2, true));
  CHECK(gate.evaluate(14.2, true));
  gate.notify_event(14.5);                  // a gear change
  CHECK_FALSE(gate.evaluate(15.4, true));   // within hold
  CHECK_FALSE(gate.evaluate(15.5, true));   // hold over, settle starts
  CHECK_FALSE(gate.evaluate(17.4, true));
  CHECK(gate.evaluate(17.5, true));
  gate.close();
  CHECK_FALSE(gate.evaluate(17.6, true));
  CHECK(gate.evaluate(19.6, true));
}
