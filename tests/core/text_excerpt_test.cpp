#include "core/text_excerpt.hpp"

#include <catch2/catch.hpp>
#include <string>

namespace wb {

TEST_CASE("quoted_excerpt shows printable text as it is", "[text_excerpt]") {
  CHECK(quoted_excerpt("t_s,speed_kmh") == "'t_s,speed_kmh'");
  CHECK(quoted_excerpt("") == "''");
}

TEST_CASE("quoted_excerpt escapes what a terminal would misread", "[text_excerpt]") {
  CHECK(quoted_excerpt("\xEF\xBB\xBFt_s") == "'\\xEF\\xBB\\xBFt_s'");  // a UTF-8 byte-order mark
  CHECK(quoted_excerpt(std::string("a\0b", 3)) == "'a\\x00b'");
  CHECK(quoted_excerpt("\x1B[2J") == "'\\x1B[2J'");  // an escape sequence would clear the screen
  CHECK(quoted_excerpt("tab\there\r") == "'tab\\x09here\\x0D'");
}

TEST_CASE("quoted_excerpt cuts long lines", "[text_excerpt]") {
  const std::string line(1000, 'x');
  const std::string shown = quoted_excerpt(line, 10);
  CHECK(shown == "'xxxxxxxxxx'...");
  CHECK(quoted_excerpt("0123456789", 10) == "'0123456789'");
}

}  // namespace wb
