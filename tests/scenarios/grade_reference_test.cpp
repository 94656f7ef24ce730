// The grade reference of a replay: exact at its rows, linear between them, NaN outside them, read
// in one pass for a forward-moving clock; every bad file is refused with its file and line.

#include "scenarios/grade_reference.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

using Catch::Contains;

GradeReference parsed(const std::string& text) {
  std::istringstream in(text);
  return GradeReference::parse(in, "grade.csv");
}

// The message of the InputError `text` raises, or "accepted".
std::string refused(const std::string& text) {
  try {
    parsed(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST_CASE("grade reference: exact at its rows, linear between them, NaN outside", "[grade_reference]") {
  const GradeReference r = parsed("t_s,grade_pct\n10,0\n20,4\n\n30, -2 \n");
  CHECK(r.rows() == 3);
  CHECK(r.start_s() == 10.0);
  CHECK(r.end_s() == 30.0);
  CHECK(r.path() == "grade.csv");
  // at the rows: atan(pct/100), bit for bit
  CHECK(r.grade_rad_at(10.0) == 0.0);
  CHECK(r.grade_rad_at(20.0) == std::atan(0.04));
  CHECK(r.grade_rad_at(30.0) == std::atan(-0.02));
  // between rows: the weighted mean of the two rows' angles (to a few ulps of rounding)
  CHECK(r.grade_rad_at(15.0) == Approx(0.5 * std::atan(0.04)).epsilon(1e-13));
  CHECK(r.grade_rad_at(25.0) == Approx(0.5 * (std::atan(0.04) + std::atan(-0.02))).epsilon(1e-13));
  CHECK(r.grade_rad_at(27.5) == Approx(0.25 * std::atan(0.04) + 0.75 * std::atan(-0.02)).epsilon(1e-13));
  // outside the rows: no reference
  CHECK(std::isnan(r.grade_rad_at(9.999)));
  CHECK(std::isnan(r.grade_rad_at(30.001)));
  CHECK(std::isnan(r.grade_rad_at(std::nan(""))));
  // an earlier time after a later one is answered as well (searched again)
  CHECK(r.grade_rad_at(12.5) == Approx(0.25 * std::atan(0.04)).epsilon(1e-13));
  CHECK(r.grade_rad_at(30.0) == std::atan(-0.02));
  CHECK(r.grade_rad_at(10.0) == 0.0);
}

TEST_CASE("grade reference: a forward clock gives what a fresh reference gives at every time", "[grade_reference]") {
  std::string text = "t_s,grade_pct\n";
  for (int i = 0; i <= 200; ++i) text += std::to_string(1717747200 + 3 * i) + "," + std::to_string(std::sin(0.1 * i) * 8.0) + "\n";
  const GradeReference forward = parsed(text);
  for (double t = 1717747199.0; t <= 1717747200.0 + 601.0; t += 0.25) {
    const GradeReference fresh = parsed(text);  // its first call searches from the start
    const double a = forward.grade_rad_at(t), b = fresh.grade_rad_at(t);
    INFO(t);
    CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
  }
}

TEST_CASE("grade reference: one row covers its own instant only; CRLF and a byte-order mark are read", "[grade_reference]") {
  const GradeReference one = parsed("\xEF\xBB\xBFt_s,grade_pct\r\n5,3\r\n");
  CHECK(one.grade_rad_at(5.0) == std::atan(0.03));
  CHECK(std::isnan(one.grade_rad_at(5.01)));
  CHECK(std::isnan(one.grade_rad_at(4.99)));
  CHECK(parsed("t_s,grade_pct\n0,100\n1,-100\n").grade_rad_at(0.0) == Approx(std::atan(1.0)));
}

TEST_CASE("grade reference: every bad file is refused with its file, line and the range", "[grade_reference]") {
  CHECK(refused("") == "grade.csv: the grade reference file is empty");
  CHECK(refused("t_s,grade_pct\n") == "grade.csv:1: a grade reference needs at least one row");
  CHECK(refused("t_s,grade_pct\n\n\n") == "grade.csv:3: a grade reference needs at least one row");
  CHECK_THAT(refused("0,1\n1,2\n"), Contains("grade.csv:1:1: expected the header 't_s,grade_pct', found '0,1'"));
  CHECK_THAT(refused("time,grade\n0,1\n"), Contains("grade.csv:1:1: expected the header 't_s,grade_pct', found 'time,grade'"));
  CHECK_THAT(refused("t_s,speed_kmh\n0,1\n"), Contains("grade.csv:1:1: expected the header 't_s,grade_pct'"));
  CHECK(refused("t_s,grade_pct\n0,1\n1\n") == "grade.csv:3:1: expected 't_s,grade_pct' as two numbers, found '1'");
  CHECK(refused("t_s,grade_pct\n0,1\n1,2,3\n") == "grade.csv:3:1: expected 't_s,grade_pct' as two numbers, found 3 fields in '1,2,3'");
  CHECK(refused("t_s,grade_pct\n0,1\n1,steep\n") == "grade.csv:3:1: expected 't_s,grade_pct' as two numbers, found '1,steep'");
  CHECK(refused("t_s,grade_pct\n0,1\nnoon,2\n") == "grade.csv:3:1: expected 't_s,grade_pct' as two numbers, found 'noon,2'");
  CHECK(refused("t_s,grade_pct\n0,1\n1,\n") == "grade.csv:3:1: expected 't_s,grade_pct' as two numbers, found '1,'");
  CHECK_THAT(refused("t_s,grade_pct\n0,1\n1,\x01\x02\n"), Contains("grade.csv:3:1:") && Contains("\\x01\\x02"));
  // NaN and infinity are numbers to from_chars, not to a reference
  CHECK_THAT(refused("t_s,grade_pct\n0,1\n1,nan\n"), Contains("grade.csv:3:3: grade_pct = ") && Contains("is outside [-100, 100]"));
  CHECK_THAT(refused("t_s,grade_pct\n0,1\n1,-inf\n"), Contains("grade.csv:3:3: grade_pct = ") && Contains("is outside [-100, 100]"));
  CHECK_THAT(refused("t_s,grade_pct\ninf,1\n"), Contains("grade.csv:2:1: t_s = ") && Contains("is outside [0, inf)"));
  CHECK_THAT(refused("t_s,grade_pct\nnan,1\n"), Contains("grade.csv:2:1: t_s = ") && Contains("is outside [0, inf)"));
  CHECK(refused("t_s,grade_pct\n0,1\n1, 100.5\n") == "grade.csv:3:3: grade_pct = 100.5 is outside [-100, 100]");
  CHECK(refused("t_s,grade_pct\n0,-101\n") == "grade.csv:2:3: grade_pct = -101 is outside [-100, 100]");
  CHECK(refused("t_s,grade_pct\n-1,0\n") == "grade.csv:2:1: t_s = -1 is outside [0, inf): times are the log's clock [s]");
  CHECK(refused("t_s,grade_pct\n0,1\n2,1\n2,1\n") == "grade.csv:4:1: t_s = 2 does not increase (the row before has 2)");
  CHECK(refused("t_s,grade_pct\n0,1\n2,1\n\n1,1\n") == "grade.csv:5:1: t_s = 1 does not increase (the row before has 2)");
}

TEST_CASE("grade reference: a file that is not there is refused by its path", "[grade_reference]") {
  test::TempDir dir;
  const std::string missing = dir.file("no_such.csv");
  CHECK_THROWS_WITH(GradeReference::load(missing), missing + ": cannot open the grade reference file");
  const std::string good = dir.write("grade.csv", "t_s,grade_pct\n0,2\n");
  CHECK(GradeReference::load(good).grade_rad_at(0.0) == std::atan(0.02));
}

}  // namespace
}  // namespace wb
