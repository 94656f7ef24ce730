#include "core/time_series_csv.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/text_excerpt.hpp"

namespace wb {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";  // what a spreadsheet puts before the header

bool parse_double(std::string_view text, double& out) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  while (last > first && last[-1] == ' ') --last;
  const auto result = std::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last;
}

}  // namespace

TimeSeriesCsv::TimeSeriesCsv(std::string header, std::string what, std::size_t min_rows)
    : header_(std::move(header)), what_(std::move(what)), min_rows_(min_rows) {}

void TimeSeriesCsv::fail(const std::string& path, int line, int column, const std::string& what) {
  throw InputError(SourceLocation{path, line, column, ""}, what);
}

std::string TimeSeriesCsv::read_file(const std::string& path) const {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, 0, "cannot open the " + what_ + " file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<TimeSeriesRow> TimeSeriesCsv::parse(std::string_view rest, const std::string& path, const RowCheck& check) const {
  if (rest.substr(0, kUtf8Bom.size()) == kUtf8Bom) rest.remove_prefix(kUtf8Bom.size());
  std::vector<TimeSeriesRow> rows;
  int line_number = 0;
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    if (line_number == 1) {
      if (line.substr(0, header_.size()) != header_) {
        fail(path, 1, 1, "expected the header '" + header_ + "', found " + quoted_excerpt(line));
      }
      continue;
    }
    if (line.empty()) continue;
    const auto comma = line.find(',');
    TimeSeriesRow row;
    row.line = line_number;
    if (comma != std::string_view::npos && line.find(',', comma + 1) != std::string_view::npos) {
      const auto fields = 1 + std::count(line.begin(), line.end(), ',');
      fail(path, line_number, 1,
           "expected '" + header_ + "' as two numbers, found " + std::to_string(fields) + " fields in " + quoted_excerpt(line));
    }
    if (comma == std::string_view::npos || !parse_double(line.substr(0, comma), row.t_s) ||
        !parse_double(line.substr(comma + 1), row.value)) {
      fail(path, line_number, 1, "expected '" + header_ + "' as two numbers, found " + quoted_excerpt(line));
    }
    row.value_column = static_cast<int>(comma) + 2;
    check(row, rows);
    if (!rows.empty() && !(row.t_s > rows.back().t_s)) {
      fail(path, line_number, 1,
           header_.substr(0, header_.find(',')) + " = " + format_number(row.t_s) + " does not increase (the row before has " +
               format_number(rows.back().t_s) + ")");
    }
    rows.push_back(row);
  }
  if (line_number == 0) fail(path, 0, 0, "the " + what_ + " file is empty");
  if (rows.size() < min_rows_) {
    const std::string count = min_rows_ == 1 ? "one row" : min_rows_ == 2 ? "two rows" : std::to_string(min_rows_) + " rows";
    fail(path, line_number, 0, "a " + what_ + " needs at least " + count);
  }
  return rows;
}

TimeSeriesColumns TimeSeriesCsv::columns(const std::vector<TimeSeriesRow>& rows, double (*convert)(double)) {
  TimeSeriesColumns c;
  c.t.reserve(rows.size());
  c.value.reserve(rows.size());
  for (const TimeSeriesRow& row : rows) {
    c.t.push_back(row.t_s);
    c.value.push_back(convert ? convert(row.value) : row.value);
  }
  return c;
}

}  // namespace wb
