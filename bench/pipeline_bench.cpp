/// @file
/// Micro benchmarks of the stages of one tick, and the whole 30-minute benchmark drive.
/// Run: build/bench/wb_bench   (Google Benchmark; compare ratios within one run, the machines are shared)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "can/asc_log.hpp"
#include "can/can_bus.hpp"
#include "can/candump_log.hpp"
#include "can/can_decoder.hpp"
#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/mlp_mass.hpp"
#include "estimators/mlp_trainers.hpp"
#include "plant/longitudinal_plant.hpp"
#include "plant/make_plant.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"

namespace {

const wb::ScenarioSpec& highway() {
  static const wb::ScenarioSpec s = wb::load_scenario(std::string(WB_SOURCE_LIBRARY_DIR) + "/truck_highway_30min.toml");
  return s;
}

// One 10 ms plant tick of the truck at highway speed in top gear, pedal held, with the full or the
// rigid driveline.
void BM_PlantTick(benchmark::State& state, wb::DrivelineModel model) {
  const wb::ScenarioSpec& s = highway();
  const wb::Road road = wb::Road::constant_grade(0.0);
  wb::PlantOptions options;
  options.model = model;
  const std::unique_ptr<wb::Plant> owner = wb::make_plant(wb::true_vehicle(s), road, options);
  wb::Plant& plant = *owner;
  plant.reset(0.0, 0.0, 22.0);
  wb::Controls c;
  c.clutch_depressed = false;
  c.gear_request = 6;
  c.accelerator_pedal = 0.6;
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    plant.advance(c, t);
    benchmark::DoNotOptimize(plant.truth());
  }
}
BENCHMARK_CAPTURE(BM_PlantTick, full, wb::DrivelineModel::kFull);
BENCHMARK_CAPTURE(BM_PlantTick, rigid, wb::DrivelineModel::kRigid);

// The highway truck's bus, and its truth cruising at 22 m/s in top gear.
wb::CanBus highway_bus() {
  const wb::ScenarioSpec& s = highway();
  return wb::CanBus(wb::message_catalog(s.vehicle.catalog), s.bus, s.sensors,
                    wb::sensor_calibration(wb::nominal_vehicle(s.vehicle)), 1);
}
wb::TruthSample cruising() {
  wb::TruthSample x;
  x.speed_mps = 22.0;
  x.wheel_speed_radps = 44.0;
  x.engine_speed_radps = 190.0;
  return x;
}

// Sensors and J1939 encoding of one 10 ms tick (about one frame on average).
void BM_BusEmitTick(benchmark::State& state) {
  wb::CanBus bus = highway_bus();
  wb::TruthSample a = cruising(), b = cruising();
  std::vector<wb::CanFrame> frames;
  double t = 0.0;
  for (auto _ : state) {
    a.t_s = t;
    t += 0.01;
    b.t_s = t;
    frames.clear();
    bus.emit(a, b, frames);
    benchmark::DoNotOptimize(frames.data());
  }
}
BENCHMARK(BM_BusEmitTick);

// Decoding one frame into the snapshot.
void BM_DecodeFrame(benchmark::State& state) {
  const wb::ScenarioSpec& s = highway();
  const wb::MessageCatalog& catalog = wb::message_catalog(s.vehicle.catalog);
  wb::CanBus bus(catalog, s.bus, s.sensors, wb::sensor_calibration(wb::nominal_vehicle(s.vehicle)), 1);
  wb::TruthSample a, b;
  b.t_s = 1.0;
  std::vector<wb::CanFrame> frames;
  bus.emit(a, b, frames);
  wb::CanDecoder decoder(catalog);
  wb::SignalSnapshot snapshot(catalog.signals().size());
  std::size_t i = 0;
  for (auto _ : state) {
    decoder.decode(frames[i++ % frames.size()], snapshot);
    benchmark::DoNotOptimize(snapshot);
  }
}
BENCHMARK(BM_DecodeFrame);

// A log of the benchmark drive's bus: its first 600 s, about 60 000 frames (the bus with its
// sensors at the highway truth, frames from every message at its own rate).
template <class Writer>
const std::string& bus_log_text() {
  static const std::string text = [] {
    wb::CanBus bus = highway_bus();
    wb::TruthSample a = cruising(), b = cruising();
    b.t_s = 600.0;
    std::vector<wb::CanFrame> frames;
    bus.emit(a, b, frames);
    std::ostringstream out;
    Writer writer(out);
    for (const wb::CanFrame& f : frames) writer.write(f);
    return out.str();
  }();
  return text;
}

// Reading a log and decoding every frame into the snapshot, per frame: the replay path's front end.
template <class Reader, class Writer>
void BM_ReadDecodeLog(benchmark::State& state) {
  const std::string& text = bus_log_text<Writer>();
  const wb::MessageCatalog& catalog = wb::message_catalog(highway().vehicle.catalog);
  wb::CanDecoder decoder(catalog);
  wb::SignalSnapshot snapshot(catalog.signals().size());
  std::int64_t frames = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    Reader reader(in, "bus.log");
    wb::CanFrame frame;
    while (reader.next(frame)) {
      decoder.decode(frame, snapshot);
      ++frames;
    }
    benchmark::DoNotOptimize(snapshot);
  }
  state.SetItemsProcessed(frames);
  state.counters["bytes_per_frame"] = static_cast<double>(text.size()) * static_cast<double>(state.iterations()) / static_cast<double>(frames);
}
BENCHMARK_TEMPLATE(BM_ReadDecodeLog, wb::CandumpReader, wb::CandumpWriter)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ReadDecodeLog, wb::AscReader, wb::AscWriter)->Unit(benchmark::kMillisecond);

// One rls_mff update per decoded frame, on the frame stream of the benchmark drive (recorded once:
// the snapshot each update saw), so the figure is the estimator's alone. Reported per frame; the
// counter says how many of them carried a new wheel speed (the updates that run the RLS).
// The decoded bus of a reference drive, as every frame leaves it: (frame time, snapshot), up to
// 100 000 frames.
struct RecordedBus {
  wb::ScenarioSpec scenario;
  std::vector<std::pair<double, wb::SignalSnapshot>> frames;
};

const RecordedBus& recorded_bus(const std::string& name) {
  static std::map<std::string, RecordedBus> buses;
  RecordedBus& b = buses[name];
  if (!b.frames.empty()) return b;
  b.scenario = wb::load_scenario(std::string(WB_SOURCE_LIBRARY_DIR) + "/" + name + ".toml");
  wb::RunSinks sinks;
  sinks.after_update = [&](std::size_t index, const wb::Estimator&, const wb::SignalSnapshot& snapshot) {
    if (index == 0 && b.frames.size() < 100000) b.frames.emplace_back(0.0, snapshot);
  };
  wb::run_closed_loop(b.scenario, sinks);
  for (auto& [t, snapshot] : b.frames) {  // the frame time: the newest receive time in the snapshot
    for (std::size_t i = 0; i < snapshot.size(); ++i) t = std::max(t, snapshot.get(i).t_s);
  }
  return b;
}

// One estimator's update on every frame of a recorded drive, with its default parameters.
void BM_EstimatorUpdate(benchmark::State& state, const std::string& type, const std::string& drive) {
  const RecordedBus& bus = recorded_bus(drive);
  const wb::NominalVehicle nominal = wb::nominal_vehicle(bus.scenario.vehicle);
  const wb::SignalSet& signals = wb::message_catalog(bus.scenario.vehicle.catalog).signals();
  std::unique_ptr<wb::Estimator> estimator = wb::make_estimator(type, type, {}, nominal, signals);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [t, snapshot] = bus.frames[i];
    estimator->update(t, snapshot);
    benchmark::DoNotOptimize(estimator->estimate());
    if (++i == bus.frames.size()) {  // start the drive again with a fresh estimator
      state.PauseTiming();
      estimator = wb::make_estimator(type, type, {}, nominal, signals);
      i = 0;
      state.ResumeTiming();
    }
  }
  state.counters["frames_recorded"] = static_cast<double>(bus.frames.size());
}

// One update benchmark per registered estimator, on the first reference drive whose bus and vehicle
// it runs on with its default parameters (an estimator that needs a file, e.g. weights, has none).
void register_estimator_benchmarks() {
  const std::vector<std::string> drives = {"truck_highway_30min", "shuttle_ocbc", "tracked_cbd_cement", "truck_regional_gnss"};
  for (const wb::EstimatorInfo& info : wb::estimator_catalog()) {
    for (const std::string& drive : drives) {
      const wb::ScenarioSpec s = wb::load_scenario(std::string(WB_SOURCE_LIBRARY_DIR) + "/" + drive + ".toml");
      const wb::SignalSet& signals = wb::message_catalog(s.vehicle.catalog).signals();
      try {
        wb::make_estimator(info.type, info.type, {}, wb::nominal_vehicle(s.vehicle), signals);
      } catch (const wb::InputError&) {
        continue;  // not on this vehicle or bus
      }
      benchmark::RegisterBenchmark(("BM_EstimatorUpdate/" + info.type + "/" + drive).c_str(),
                                   [type = info.type, drive](benchmark::State& state) { BM_EstimatorUpdate(state, type, drive); });
      break;
    }
  }
}

// The mlp estimator's training ([RTME 2023] §2.4: 10 000 trips, 80/20) on 10 000 synthetic rows of
// its five inputs (engine speed, wheel speed, % torque, GVW, grade in their ranges, the mass a
// smooth function of them) with the default MlpAdamOptions (64 hidden units, 200 epochs, batches of
// 64). The target: under 10 s.
void BM_MlpTrain(benchmark::State& state) {
  constexpr int kRows = 10000;
  std::mt19937_64 rng(1);
  const auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Eigen::MatrixXd x(kRows, 5);
  Eigen::VectorXd y(kRows);
  for (int i = 0; i < kRows; ++i) {
    x.row(i) << 1200.0 + 800.0 * u(), 40.0 + 35.0 * u(), 40.0 + 50.0 * u(), 19000.0, 1.5 * u();
    y(i) = std::log(7500.0 + 100.0 * (x(i, 2) - 40.0) * (1.0 + 0.3 * x(i, 4)) + 20.0 * (x(i, 1) - 40.0));
  }
  const wb::Mlp::Names names{wb::mlp_mass_input_names(), wb::kMlpMassTarget};
  for (auto _ : state) benchmark::DoNotOptimize(wb::train_mlp_by_adam(x, y, wb::MlpAdamOptions{}, names));
  state.counters["rows"] = kRows;
}
BENCHMARK(BM_MlpTrain)->Unit(benchmark::kSecond)->Iterations(1);

// A whole run without trace files (scenario path relative to the repository); the counter is the
// real-time factor. The rigid 30-minute drive is the foundation's model, the others each vehicle's
// shipped scenario with its full driveline, on the longitudinal and on the multibody plant.
void BM_Run(benchmark::State& state, const char* path) {
  const wb::ScenarioSpec s = wb::load_scenario(std::string(WB_SOURCE_DIR) + "/" + path);
  double simulated = 0.0;
  for (auto _ : state) {
    const wb::RunResult r = wb::run_closed_loop(s);
    simulated += r.simulated_s;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Run, truck_highway_30min_rigid, "bench/scenarios/truck_highway_30min_rigid.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, truck_highway_30min, "scenarios/library/truck_highway_30min.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, truck_udds_hdv, "scenarios/library/truck_udds_hdv.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, tractor_udds_hdv, "scenarios/library/tractor_udds_hdv.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, shuttle_ocbc, "scenarios/library/shuttle_ocbc.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, tracked_cbd_cement, "scenarios/library/tracked_cbd_cement.toml")->Unit(benchmark::kMillisecond);
// The multibody reference plant on the same scenarios.
BENCHMARK_CAPTURE(BM_Run, truck_udds_hdv_multibody, "scenarios/library/truck_udds_hdv_multibody.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, tractor_udds_hdv_multibody, "bench/scenarios/tractor_udds_hdv_multibody.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, shuttle_ocbc_multibody, "bench/scenarios/shuttle_ocbc_multibody.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run, tracked_cbd_cement_multibody, "bench/scenarios/tracked_cbd_cement_multibody.toml")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  register_estimator_benchmarks();  // after static initialisation, when every estimator has registered
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
