#include "scenarios/grade_reference.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <limits>
#include <utility>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/time_series_csv.hpp"
#include "road_profiles/road.hpp"

namespace wb {
namespace {

const TimeSeriesCsv& reference_format() {
  static const TimeSeriesCsv format("t_s,grade_pct", "grade reference", /* min_rows = */ 1);
  return format;
}

}  // namespace

GradeReference::GradeReference(std::string path, std::vector<double> t_s, std::vector<double> grade_rad)
    : path_(std::move(path)), t_s_(std::move(t_s)), grade_rad_(std::move(grade_rad)) {
  WB_CHECK(!t_s_.empty() && t_s_.size() == grade_rad_.size(), "a grade reference has matching, non-empty rows");
}

GradeReference GradeReference::load(const std::string& path) {
  const std::string text = reference_format().read_file(path);
  std::istringstream in(text);
  return parse(in, path);
}

GradeReference GradeReference::parse(std::istream& in, const std::string& path) {
  const std::string text(std::istreambuf_iterator<char>(in), {});
  const auto check = [&](const TimeSeriesRow& row, const std::vector<TimeSeriesRow>&) {
    if (!(std::isfinite(row.t_s) && row.t_s >= 0.0)) {
      TimeSeriesCsv::fail(path, row.line, 1,
                          "t_s = " + format_number(row.t_s) + " is outside [0, inf): times are the log's clock [s]");
    }
    if (!(std::abs(row.value) <= kMaxGradePct)) {
      TimeSeriesCsv::fail(path, row.line, row.value_column,
                          "grade_pct = " + format_number(row.value) + " is outside [" + format_number(-kMaxGradePct) + ", " +
                              format_number(kMaxGradePct) + "]");
    }
  };
  TimeSeriesColumns c = TimeSeriesCsv::columns(reference_format().parse(text, path, check), grade_pct_to_rad);
  return GradeReference(path, std::move(c.t), std::move(c.value));
}

double GradeReference::grade_rad_at(double t_s) const {
  const std::size_t n = t_s_.size();
  if (!(t_s >= t_s_.front() && t_s <= t_s_.back())) return std::numeric_limits<double>::quiet_NaN();  // NaN too
  if (n == 1) return grade_rad_.front();
  if (t_s < t_s_[segment_]) {  // back in time: search again
    segment_ = static_cast<std::size_t>(std::upper_bound(t_s_.begin(), t_s_.end(), t_s) - t_s_.begin()) - 1;
  }
  while (segment_ + 2 < n && t_s >= t_s_[segment_ + 1]) ++segment_;  // forward: each row passed once
  const std::size_t i = std::min(segment_, n - 2);
  const double w = (t_s - t_s_[i]) / (t_s_[i + 1] - t_s_[i]);
  return w >= 1.0 ? grade_rad_[i + 1] : grade_rad_[i] + w * (grade_rad_[i + 1] - grade_rad_[i]);
}

}  // namespace wb
