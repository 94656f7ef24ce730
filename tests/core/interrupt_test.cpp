#include "core/interrupt.hpp"

#include <catch2/catch.hpp>
#include <csignal>

namespace wb {

TEST_CASE("a stop request turns into Interrupted at the next check", "[interrupt]") {
  clear_interrupt();
  CHECK_NOTHROW(check_interrupt());
  CHECK(interrupt_signal() == 0);
  request_interrupt(SIGTERM);
  CHECK(interrupt_signal() == SIGTERM);
  CHECK_THROWS_WITH(check_interrupt(), "interrupted by SIGTERM");
  try {
    check_interrupt();
  } catch (const Interrupted& e) {
    CHECK(e.signal() == SIGTERM);
  }
  clear_interrupt();
  CHECK_NOTHROW(check_interrupt());
}

TEST_CASE("the installed handler records a raised SIGINT instead of dying", "[interrupt]") {
  clear_interrupt();
  install_interrupt_handlers();
  std::raise(SIGINT);
  CHECK(interrupt_signal() == SIGINT);
  CHECK_THROWS_AS(check_interrupt(), Interrupted);
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace wb
