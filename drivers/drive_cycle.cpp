#include "drivers/drive_cycle.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <vector>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

bool parse_double(const std::string& text, double& out) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  while (last > first && (last[-1] == ' ' || last[-1] == '\r')) --last;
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

DriveCycle::DriveCycle(std::string name, LinearTable speed_mps) : name_(std::move(name)), speed_(std::move(speed_mps)) {}

DriveCycle DriveCycle::load_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot open the drive cycle file");
  std::string line;
  int line_number = 0;
  std::vector<double> t, v;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1) {
      if (line.rfind("t_s,speed_kmh", 0) != 0) {
        throw InputError(SourceLocation{path, 1, 1, ""}, "expected the header 't_s,speed_kmh', found '" + line + "'");
      }
      continue;
    }
    if (line.empty() || line == "\r") continue;
    const auto comma = line.find(',');
    double time_s = 0.0, speed_kmh = 0.0;
    if (comma == std::string::npos || !parse_double(line.substr(0, comma), time_s) ||
        !parse_double(line.substr(comma + 1), speed_kmh)) {
      throw InputError(SourceLocation{path, line_number, 1, ""},
                       "expected 't_s,speed_kmh' as two numbers, found '" + line + "'");
    }
    if (!(speed_kmh >= 0.0 && speed_kmh < 400.0)) {
      throw InputError(SourceLocation{path, line_number, static_cast<int>(comma) + 2, ""},
                       "speed_kmh = " + line.substr(comma + 1) + " is outside [0, 400)");
    }
    if (!std::isfinite(time_s)) {
      throw InputError(SourceLocation{path, line_number, 1, ""}, "t_s = " + line.substr(0, comma) + " is not a finite number");
    }
    if (!t.empty() && !(time_s > t.back())) {
      throw InputError(SourceLocation{path, line_number, 1, ""}, "t_s does not increase");
    }
    t.push_back(time_s);
    v.push_back(speed_kmh * kKmhToMps);
  }
  if (t.size() < 2) throw InputError(SourceLocation{path, line_number, 0, ""}, "a drive cycle needs at least two rows");
  return DriveCycle(stem(path), LinearTable(std::move(t), std::move(v)));
}

void write_cycle_csv(std::ostream& out, const DriveCycle& cycle) {
  const LinearTable& table = cycle.table();
  out << "t_s,speed_kmh\n";
  for (std::size_t i = 0; i < table.x().size(); ++i) {
    out << format_number(table.x()[i]) << ',' << format_number(exact_in_units(table.y()[i], kKmhToMps)) << '\n';
  }
}

double DriveCycle::accel_mps2(double t_s, double half_window_s) const {
  return (speed_(t_s + half_window_s) - speed_(t_s - half_window_s)) / (2.0 * half_window_s);
}

}  // namespace wb
