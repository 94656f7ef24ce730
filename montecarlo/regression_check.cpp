#include "montecarlo/regression_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "scenarios/run_directory.hpp"

namespace wb {
namespace {

// The metric a statistic's name is of: "p95_final_mass_error_pct" → final_mass_error_pct.
const MetricField& field_of(const std::string& statistic) {
  const MetricField* f = find_metric(statistic.substr(statistic.find('_') + 1));
  WB_CHECK(f != nullptr, "statistic '" + statistic + "' of no metric");
  return *f;
}

// Compared by badness (run_metrics.hpp), so the tolerance bounds how much worse a value may get.
StatisticChange compare(const std::string& cell, const std::string& statistic, double baseline, double now, double tolerance) {
  StatisticChange c{cell, statistic, baseline, now, tolerance, StatisticChange::Verdict::kSame, ""};
  const bool had = std::isfinite(baseline), has = std::isfinite(now);
  if (!had && !has) return c;
  if (had && !has) {
    c.verdict = StatisticChange::Verdict::kRegressed;
    c.why = fmt::format("{:.6g} before, none now", baseline);
    return c;
  }
  if (!had) {
    c.verdict = StatisticChange::Verdict::kImproved;
    c.why = fmt::format("none before, {:.6g} now", now);
    return c;
  }
  const Better better = field_of(statistic).better;
  const double worse_by = badness(better, now) - badness(better, baseline);
  if (std::abs(worse_by) > tolerance) {
    c.verdict = worse_by > 0.0 ? StatisticChange::Verdict::kRegressed : StatisticChange::Verdict::kImproved;
    c.why = fmt::format("{:.6g} → {:.6g} ({} by {:.3g}, tolerance {:.3g})", baseline, now, worse_by > 0.0 ? "worse" : "better",
                        std::abs(worse_by), tolerance);
  }
  return c;
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace

std::string cell_id(const CellSummary& cell, const std::vector<std::string>& factor_keys) {
  std::string id = "payload_kg=" + format_number(cell.payload_kg);
  if (cell.grade_pct) id += ", grade_pct=" + format_number(*cell.grade_pct);
  for (std::size_t f = 0; f < cell.levels.size(); ++f) id += ", " + factor_keys[f] + "=" + cell.levels[f];
  return id + ", estimator=" + cell.estimator;
}

Baseline make_baseline(const std::string& study, const std::vector<CellSummary>& cells, const std::vector<std::string>& factor_keys,
                       const std::map<std::string, double>& tolerances) {
  Baseline b;
  b.study = study;
  for (const MetricField& f : metric_fields()) {
    const auto given = tolerances.find(f.name);
    b.tolerances[f.name] = given == tolerances.end() ? f.tolerance : given->second;
  }
  for (const CellSummary& c : cells) {
    std::map<std::string, double>& stats = b.cells[cell_id(c, factor_keys)];
    for (std::size_t m = 0; m < metric_fields().size(); ++m) {
      const MetricField& f = metric_fields()[m];
      stats[std::string("mean_") + f.name] = c.metrics[m].mean;
      // a signed error's P95 is of its magnitude: a bias that changes side is no improvement
      stats[std::string("p95_") + f.name] = f.better == Better::kSmallerMagnitude ? c.metrics[m].p95_magnitude : c.metrics[m].p95;
    }
  }
  return b;
}

Baseline parse_baseline(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {  // a number beyond a double's range
    throw InputError(SourceLocation{path, 0, 0, ""}, "not a baseline: " + std::string(e.what()));
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset: the line and column of it, for the message.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const int column = static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
    throw InputError(SourceLocation{path, line, column, ""}, "not JSON: " + std::string(e.what()));
  }
  const auto fail = [&](const std::string& key, const std::string& what) { throw InputError(SourceLocation{path, 0, 0, key}, what); };
  if (!j.is_object()) fail("", "expected a JSON object with study, tolerances and cells");
  Baseline b;
  if (!j.contains("study") || !j["study"].is_string()) fail("study", "expected the study's name as a string");
  b.study = j["study"].get<std::string>();
  if (!j.contains("tolerances") || !j["tolerances"].is_object()) fail("tolerances", "expected an object of metric: tolerance");
  for (const auto& [metric, value] : j["tolerances"].items()) {
    if (find_metric(metric) == nullptr) fail("tolerances." + metric, "no such metric");
    if (!value.is_number() || !(value.get<double>() >= 0.0)) fail("tolerances." + metric, "expected a number ≥ 0");
    b.tolerances[metric] = value.get<double>();
  }
  for (const MetricField& f : metric_fields()) b.tolerances.emplace(f.name, f.tolerance);
  if (!j.contains("cells") || !j["cells"].is_object()) fail("cells", "expected an object of cell: statistics");
  for (const auto& [cell, stats] : j["cells"].items()) {
    if (!stats.is_object()) fail("cells." + cell, "expected an object of statistic: value");
    for (const auto& [statistic, value] : stats.items()) {
      const std::size_t cut = statistic.find('_');
      const std::string stat = statistic.substr(0, cut);
      if (cut == std::string::npos || (stat != "mean" && stat != "p95") || find_metric(statistic.substr(cut + 1)) == nullptr) {
        fail("cells." + cell + "." + statistic, "expected mean_<metric> or p95_<metric> of a metric weighbridge has");
      }
      if (!value.is_null() && !value.is_number()) fail("cells." + cell + "." + statistic, "expected a number or null");
      b.cells[cell][statistic] = value.is_null() ? std::nan("") : value.get<double>();
    }
  }
  return b;
}

Baseline read_baseline(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot open the baseline");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_baseline(text.str(), path);
}

void write_baseline(std::ostream& out, const Baseline& b) {
  nlohmann::json cells = nlohmann::json::object();
  for (const auto& [cell, stats] : b.cells) {
    nlohmann::json s = nlohmann::json::object();
    for (const auto& [statistic, value] : stats) s[statistic] = number_or_null(value);
    cells[cell] = s;
  }
  const nlohmann::json j = {{"study", b.study}, {"tolerances", b.tolerances}, {"cells", cells}};
  out << j.dump(2) << '\n';
}

std::vector<StatisticChange> compare_to_baseline(const Baseline& baseline, const Baseline& now) {
  std::vector<StatisticChange> changes;
  for (const auto& [cell, stats] : baseline.cells) {
    const auto found = now.cells.find(cell);
    for (const auto& [statistic, value] : stats) {
      const double tolerance = baseline.tolerances.at(field_of(statistic).name);
      if (found == now.cells.end()) {
        changes.push_back({cell, statistic, value, std::nan(""), tolerance, StatisticChange::Verdict::kRegressed,
                           "the study no longer has this cell"});
        continue;
      }
      const auto stat = found->second.find(statistic);
      changes.push_back(compare(cell, statistic, value, stat == found->second.end() ? std::nan("") : stat->second, tolerance));
    }
  }
  for (const auto& [cell, stats] : now.cells) {
    if (baseline.cells.count(cell) != 0) continue;
    changes.push_back({cell, "(cell)", std::nan(""), std::nan(""), 0.0, StatisticChange::Verdict::kImproved, "a new cell, not in the baseline"});
  }
  return changes;
}

void write_junit(std::ostream& out, const std::string& study, const std::vector<StatisticChange>& changes) {
  std::size_t failures = 0;
  for (const StatisticChange& c : changes) failures += c.verdict == StatisticChange::Verdict::kRegressed ? 1 : 0;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << fmt::format("<testsuites>\n  <testsuite name=\"regress {}\" tests=\"{}\" failures=\"{}\">\n", xml_escaped(study),
                     changes.size(), failures);
  for (const StatisticChange& c : changes) {
    out << fmt::format("    <testcase classname=\"{}\" name=\"{}\"", xml_escaped(c.cell), xml_escaped(c.statistic));
    if (c.verdict == StatisticChange::Verdict::kRegressed) {
      out << fmt::format(">\n      <failure message=\"{}\"/>\n    </testcase>\n", xml_escaped(c.why));
    } else {
      out << "/>\n";
    }
  }
  out << "  </testsuite>\n</testsuites>\n";
}

}  // namespace wb
