#pragma once
/// @file
/// When a regression sample may update an estimator: the conditions of the moment (no brake, clutch
/// engaged, a gear, speed above a threshold, clean data) must hold, no driveline event (gear change,
/// clutch release) may lie within `hold_s`, and the conditions must have held for `settle_s`
/// (so the pre-filters have forgotten whatever they saw while the gate was shut; [Shuttle 2024] §3.6).
///
/// @system UpdateGate
///   inputs   t_s [s], conditions_hold (bool) per sample; driveline events at t_s [s]
///   output   accept (bool)
///   state    time of the last event [s], time the conditions started to hold [s]
///   parameters  hold_s [s] ≥ 0, settle_s [s] ≥ 0
///   accept(t) = conditions held on every sample in [t_open, t] ∧ t_open ≥ t_event + hold_s
///               ∧ t − t_open ≥ settle_s

namespace wb {

/// Hold-and-settle gate for estimator updates (see file comment).
class UpdateGate {
 public:
  /// Gate timing. Defaults are the rls_mff defaults.
  struct Options {
    double hold_s = 1.0;    ///< time after a gear change or clutch release with no update [s], ≥ 0
    double settle_s = 2.0;  ///< time the conditions must hold before updates are accepted [s], ≥ 0
    /// Throws InputError for a NaN or negative time.
    void validate() const;
  };

  /// A closed gate with these timings (validated).
  explicit UpdateGate(const Options& options);

  /// A driveline event (gear change, clutch release) happened at t_s: nothing is accepted before
  /// t_s + hold_s + settle_s.
  void notify_event(double t_s);
  /// Evaluates the gate for a sample at t_s whose momentary conditions are `conditions_hold`;
  /// true when the sample may update the estimator.
  bool evaluate(double t_s, bool conditions_hold);
  /// Shuts the gate (e.g. the pre-filters were reset); the settle time restarts.
  void close() { open_since_s_ = kNever; }
  /// True while the momentary conditions hold (accepting or still settling).
  bool conditions_holding() const { return open_since_s_ != kNever; }
  /// The options it was built with.
  const Options& options() const { return options_; }

 private:
  static constexpr double kNever = -1.0e300;
  Options options_;
  double last_event_s_ = kNever;
  double open_since_s_ = kNever;
};

}  // namespace wb
