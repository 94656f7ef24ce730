#include "montecarlo/study.hpp"

#include <algorithm>
#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "core/parameter_check.hpp"
#include "core/random_stream.hpp"
#include "road_profiles/road.hpp"
#include "scenarios/scenario_loader.hpp"

namespace wb {

StudySpec load_study(const std::string& path) {
  const toml::table doc = parse_toml_file(path);
  TomlTable root(doc, path, "");
  return read_study(root);
}

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot; (dot = key.find('.', from)) != std::string::npos; from = dot + 1) parts.push_back(key.substr(from, dot - from));
  parts.push_back(key.substr(from));
  return parts;
}

// The [[estimator]] table of `doc` named `name` (or of that type, where it has no name).
toml::table* estimator_table(toml::table& doc, const std::string& name) {
  toml::array* list = doc["estimator"].as_array();
  if (list == nullptr) return nullptr;
  for (toml::node& node : *list) {
    toml::table* t = node.as_table();
    if (t == nullptr) continue;
    const std::string id = (*t)["name"].value_or((*t)["type"].value_or(std::string()));
    if (id == name) return t;
  }
  return nullptr;
}

// Sets the factor's key of a scenario document to `level`, creating the tables on its way.
void set_scenario_key(toml::table& doc, const StudyFactor& factor, const toml::node& level) {
  std::vector<std::string> parts = split_key(factor.key);
  toml::table* table = &doc;
  if (parts.front() == "estimator") {
    if (parts.size() < 3) throw InputError(factor.where, "an estimator's key is estimator.NAME.KEY, NAME its [[estimator]] name");
    table = estimator_table(doc, parts[1]);
    if (table == nullptr) throw InputError(factor.where, "the base scenario has no [[estimator]] named '" + parts[1] + "'");
    parts.erase(parts.begin(), parts.begin() + 2);
  }
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!table->contains(parts[i])) table->insert(parts[i], toml::table{});
    table = (*table)[parts[i]].as_table();
    if (table == nullptr) throw InputError(factor.where, "'" + parts[i] + "' of the base scenario is not a table");
  }
  level.visit([&](const auto& value) { table->insert_or_assign(parts.back(), value); });
}

// The factors under `t` ([factors] or a table in it, at `prefix`): every array is the levels of
// the key its path spells. payload_kg and grade_pct at the top are read apart.
void read_factors(TomlTable& t, const std::string& prefix, std::vector<StudyFactor>& out) {
  for (const std::string& key : t.keys()) {
    if (prefix.empty() && (key == "payload_kg" || key == "grade_pct")) continue;
    const toml::node& node = *t.node(key);
    if (node.is_table()) {
      TomlTable sub = t.table(key);
      read_factors(sub, prefix + key + ".", out);
      continue;
    }
    const toml::array* levels = node.as_array();
    if (levels == nullptr) throw InputError(t.where(key), "expected an array of levels, or a table of factors");
    if (levels->empty()) throw InputError(t.where(key), "has no levels");
    StudyFactor f{prefix + key, *levels, t.where(key)};
    for (std::size_t i = 0; i < levels->size(); ++i) {
      const toml::node& level = *levels->get(i);
      if (!level.is_number() && !level.is_string() && !level.is_boolean()) {
        throw InputError(location_of(level, t.file(), t.path_of(key) + "[" + std::to_string(i) + "]"),
                         "a level is a number, a string or a boolean");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (level_text(level) == level_text(*levels->get(j))) {
          throw InputError(f.where, "level " + level_text(level) + " is given twice");
        }
      }
    }
    out.push_back(std::move(f));
  }
}

// Every combination of the factors' levels, the first factor outermost.
std::vector<std::vector<std::size_t>> cells_of(const std::vector<StudyFactor>& factors) {
  std::vector<std::vector<std::size_t>> cells{{}};
  for (const StudyFactor& f : factors) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& cell : cells) {
      for (std::size_t l = 0; l < f.levels.size(); ++l) {
        next.push_back(cell);
        next.back().push_back(l);
      }
    }
    cells = std::move(next);
  }
  return cells;
}

// The base scenario with one level of each factor.
ScenarioSpec cell_scenario(const StudySpec& study, const std::vector<std::size_t>& levels) {
  if (study.factors.empty()) return study.base;
  toml::table doc = study.base_document;
  for (std::size_t i = 0; i < study.factors.size(); ++i) {
    set_scenario_key(doc, study.factors[i], *study.factors[i].levels.get(levels[i]));
  }
  TomlTable root(doc, study.base_path, "");
  return read_scenario(root);
}

// "truth.rolling_resistance_scale = 1.3, driver.style = smooth"
std::string cell_text(const StudySpec& study, const std::vector<std::size_t>& levels) {
  std::string text;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    text += (text.empty() ? "" : ", ") + study.factors[i].key + " = " + level_text(*study.factors[i].levels.get(levels[i]));
  }
  return text;
}

// The payload levels against a cell's vehicle and its payload events.
void check_payloads(const StudySpec& s, const ScenarioSpec& cell, const SourceLocation& where) {
  for (const double level : s.payload_kg) {
    if (level > max_payload_kg(cell.vehicle)) {
      throw InputError(where, "level " + format_number(level) + " kg is above " + cell.vehicle.name + "'s " +
                                  format_number(max_payload_kg(cell.vehicle)) + " kg");
    }
    if (const auto out = payload_excursion(cell.vehicle, level, cell.payload_events)) {
      throw InputError(where, "level " + format_number(level) + " kg: after the scenario's payload_events[" +
                                  std::to_string(out->event) + "] the payload would be " + format_number(out->payload_kg) +
                                  " kg, outside [0, " + format_number(max_payload_kg(cell.vehicle)) + "] kg");
    }
  }
}

// Reads every cell's scenario once: a level the base scenario cannot take is refused now, at its
// factor (alone) or at [factors] (a combination), before any run starts.
void check_cells(const StudySpec& s, const SourceLocation& factors_where, const SourceLocation& payload_where) {
  const std::vector<std::size_t> base_levels(s.factors.size(), 0);
  for (std::size_t f = 0; f < s.factors.size(); ++f) {
    for (std::size_t l = 0; l < s.factors[f].levels.size(); ++l) {
      std::vector<std::size_t> levels = base_levels;
      levels[f] = l;
      try {
        cell_scenario(s, levels);
      } catch (const InputError& e) {
        throw InputError(s.factors[f].where, "level " + level_text(*s.factors[f].levels.get(l)) + ": " + e.what());
      }
    }
  }
  for (const std::vector<std::size_t>& levels : cells_of(s.factors)) {
    ScenarioSpec cell;
    try {
      cell = cell_scenario(s, levels);
    } catch (const InputError& e) {
      throw InputError(factors_where, "the cell " + cell_text(s, levels) + ": " + e.what());
    }
    check_payloads(s, cell, payload_where);
  }
}

}  // namespace

std::string level_text(const toml::node& level) {
  if (const auto x = level.value<double>()) return format_number(*x);
  if (const auto b = level.value<bool>()) return *b ? "true" : "false";
  return level.value_or(std::string());
}

StudySpec read_study(TomlTable& root) {
  const std::string& path = root.file();
  StudySpec s;
  s.source_file = path;
  TomlTable study = root.table("study");
  s.name = study.string("name");
  s.base_path = resolve_path(path, study.string("scenario"));
  const SourceLocation scenario_key = study.where("scenario");
  s.master_seed = static_cast<std::uint64_t>(study.integer_or("master_seed", 1, 0, std::numeric_limits<long long>::max()));
  s.seeds_per_cell = static_cast<int>(study.integer_or("seeds_per_cell", 1, 1, 10000));
  study.finish();
  s.base_document = parse_toml_file(s.base_path, scenario_key);
  {
    TomlTable scenario_root(s.base_document, s.base_path, "");
    s.base = read_scenario(scenario_root);
  }
  TomlTable factors = root.table("factors");
  // Within the base vehicle's range here, and each cell's vehicle's below (check_cells).
  s.payload_kg = factors.has("payload_kg") ? factors.numbers("payload_kg", 0.0, max_payload_kg(s.base.vehicle), "kg")
                                           : std::vector<double>{s.base.truth.payload_kg};
  if (factors.has("grade_pct")) s.grade_pct = factors.numbers("grade_pct", -40.0, 40.0, "%");
  // A repeated level would merge two cells into one in the summary.
  const auto reject_repeats = [&](const std::string& key, const std::vector<double>& levels) {
    for (std::size_t i = 1; i < levels.size(); ++i) {
      if (std::find(levels.begin(), levels.begin() + static_cast<long>(i), levels[i]) != levels.begin() + static_cast<long>(i)) {
        throw InputError(factors.where(key), "level " + format_number(levels[i]) + " is given twice");
      }
    }
  };
  reject_repeats("payload_kg", s.payload_kg);
  reject_repeats("grade_pct", s.grade_pct);
  read_factors(factors, "", s.factors);
  // The file's order (a TOML table's keys come sorted): by where each factor is written.
  std::stable_sort(s.factors.begin(), s.factors.end(), [](const StudyFactor& a, const StudyFactor& b) {
    return std::pair(a.where.line, a.where.column) < std::pair(b.where.line, b.where.column);
  });
  check_cells(s, factors.where(""), factors.where("payload_kg"));
  factors.finish();
  root.finish();
  return s;
}

std::vector<RunPlan> plan_runs(const StudySpec& study) {
  std::vector<RunPlan> plans;
  std::vector<std::optional<double>> grades(study.grade_pct.begin(), study.grade_pct.end());
  if (grades.empty()) grades.emplace_back();  // no grade factor: one "level", the base road
  const std::vector<std::vector<std::size_t>> cells = cells_of(study.factors);
  for (const double payload : study.payload_kg) {
    for (const std::optional<double>& grade : grades) {
      for (const std::vector<std::size_t>& levels : cells) {
        for (int r = 0; r < study.seeds_per_cell; ++r) {
          RunPlan p;
          p.index = plans.size();
          p.payload_kg = payload;
          p.grade_pct = grade;
          p.levels = levels;
          p.replicate = r;
          p.seed = derive_run_seed(study.master_seed, p.index);
          plans.push_back(p);
        }
      }
    }
  }
  return plans;
}

ScenarioSpec scenario_for(const StudySpec& study, const RunPlan& plan) {
  ScenarioSpec s = cell_scenario(study, plan.levels);
  set_run_seed(s, plan.seed);  // a random road without road.seed is the run's own
  if (!s.cycle_generator.seed) generate_cycle(s);  // a generated cycle without a fixed seed is the run's own
  s.truth.payload_kg = plan.payload_kg;
  s.driver.mass_kg = s.vehicle.unladen_mass_kg + plan.payload_kg;
  if (plan.grade_pct) {
    s.road_distance_m = {0.0};
    s.road_grade_rad = {grade_pct_to_rad(*plan.grade_pct)};
    s.road_profile = {};  // the level replaces the base scenario's profile too
  }
  return s;
}

StudyResult run_study(const StudySpec& study, int threads, const StudyProgress& progress) {
  StudyResult out;
  out.plans = plan_runs(study);
  for (const StudyFactor& f : study.factors) {
    out.factor_keys.push_back(f.key);
    out.factor_levels.emplace_back();
    for (const toml::node& level : f.levels) out.factor_levels.back().push_back(level_text(level));
  }
  out.results.resize(out.plans.size());
  std::atomic<std::size_t> done{0}, failed{0};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    // One run per task (grain 1): runs are long and uneven, and each finishes its own result slot.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.plans.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        out.results[i] = run_closed_loop(scenario_for(study, out.plans[i]));
        if (!out.results[i].ok) ++failed;
        const std::size_t n = ++done;
        if (progress) progress(n, failed.load());
      }
    }, tbb::simple_partitioner());
  });
  return out;
}

}  // namespace wb
