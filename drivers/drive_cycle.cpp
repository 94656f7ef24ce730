#include "drivers/drive_cycle.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/text_excerpt.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

constexpr std::string_view kHeader = "t_s,speed_kmh";
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";  // what a spreadsheet puts before the header

bool parse_double(std::string_view text, double& out) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  while (last > first && last[-1] == ' ') --last;
  const auto result = std::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last;
}

std::string stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

}  // namespace

DriveCycle::DriveCycle(std::string name, LinearTable speed_mps, std::string source_text)
    : name_(std::move(name)), speed_(std::move(speed_mps)), source_text_(std::move(source_text)) {}

DriveCycle DriveCycle::load_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot open the drive cycle file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path);
}

DriveCycle DriveCycle::parse_csv(std::string text, const std::string& path) {
  std::string_view rest(text);
  if (rest.substr(0, kUtf8Bom.size()) == kUtf8Bom) rest.remove_prefix(kUtf8Bom.size());
  std::vector<double> t, v;
  int line_number = 0;
  const auto fail = [&](int column, const std::string& what) {
    throw InputError(SourceLocation{path, line_number, column, ""}, what);
  };
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    if (line_number == 1) {
      if (line.substr(0, kHeader.size()) != kHeader) {
        fail(1, "expected the header '" + std::string(kHeader) + "', found " + quoted_excerpt(line));
      }
      continue;
    }
    if (line.empty()) continue;
    const auto comma = line.find(',');
    double time_s = 0.0, speed_kmh = 0.0;
    if (comma == std::string_view::npos || !parse_double(line.substr(0, comma), time_s) ||
        !parse_double(line.substr(comma + 1), speed_kmh)) {
      fail(1, "expected 't_s,speed_kmh' as two numbers, found " + quoted_excerpt(line));
    }
    const int speed_column = static_cast<int>(comma) + 2;
    if (!(speed_kmh >= 0.0 && speed_kmh < kMaxSpeedKmh)) {
      fail(speed_column, "speed_kmh = " + format_number(speed_kmh) + " is outside [0, " + format_number(kMaxSpeedKmh) + ")");
    }
    if (t.empty() && time_s != 0.0) {
      fail(1, "t_s = " + format_number(time_s) + " in the first row; a drive cycle starts at t_s = 0");
    }
    if (!std::isfinite(time_s) || time_s > kMaxDurationS) {
      fail(1, "t_s = " + format_number(time_s) + " is outside [0, " + format_number(kMaxDurationS) + "]");
    }
    if (!t.empty() && !(time_s > t.back())) {
      fail(1, "t_s = " + format_number(time_s) + " does not increase (the row before has " + format_number(t.back()) + ")");
    }
    t.push_back(time_s);
    v.push_back(speed_kmh * kKmhToMps);
  }
  if (line_number == 0) throw InputError(SourceLocation{path, 0, 0, ""}, "the drive cycle file is empty");
  if (t.size() < 2) fail(0, "a drive cycle needs at least two rows");
  return DriveCycle(stem(path), LinearTable(std::move(t), std::move(v)), std::move(text));
}

double DriveCycle::distance_m(double t_end_s) const {
  const std::vector<double>& t = speed_.x();
  const std::vector<double>& v = speed_.y();
  double distance = 0.0;
  for (std::size_t i = 1; i < t.size() && t[i - 1] < t_end_s; ++i) {
    const double t1 = std::min(t[i], t_end_s);
    const double v1 = speed_(t1);
    distance += 0.5 * (v[i - 1] + v1) * (t1 - t[i - 1]);  // exact: speed is linear between breakpoints
  }
  if (t_end_s > t.back()) distance += v.back() * (t_end_s - t.back());  // held past the end
  return distance;
}

double DriveCycle::accel_mps2(double t_s, double half_window_s) const {
  return (speed_(t_s + half_window_s) - speed_(t_s - half_window_s)) / (2.0 * half_window_s);
}

}  // namespace wb
