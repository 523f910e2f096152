#include "core/sensitivity/run_recording.hpp"

#include <algorithm>

namespace stepsynth {
namespace {

/// Forwards every call to the run and records the nodes between them.
class RecordingSystem final : public HybridSystem {
 public:
  RecordingSystem(RigidRun& run, RunRecording& rec) : run_(run), rec_(rec) {}

  int Rhs(double t, const double* y, double* ydot) override {
    const int status = run_.Rhs(t, y, ydot);
    last_t_ = t, last_ok_ = status == 0;
    Copy(y, last_y_);
    Copy(ydot, last_f_);
    return status;
  }
  int Guards(double t, const double* y, double* g) override { return run_.Guards(t, y, g); }
  int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) override {
    return run_.GuardsOf(t, y, which, g);
  }
  GuardDirections Directions() const override { return run_.Directions(); }
  double NextStop(double t) const override { return run_.NextStop(t); }
  void BeforeRestart(double t, double* y) override {
    last_ok_ = false;
    if (rec_.nodes.empty()) {
      RecordedNode n;
      n.kind = RecordedNode::Kind::kStart;
      n.t = t;
      n.pre = run_.state();
      Copy(y, n.y_pre);
      rec_.nodes.push_back(std::move(n));
    }
    run_.BeforeRestart(t, y);
    RecordedNode& n = rec_.nodes.back();
    n.restarted = true;
    n.post = run_.state();
    Copy(y, n.y_post);
    n.events_end = run_.result().events.size();
  }
  void AfterStep(double t, const double* y, StepStatus status) override {
    run_.AfterStep(t, y, status);
    rec_.nodes.back().steps.push_back(t);
    rec_.nodes.back().step_y.emplace_back();
    Copy(y, rec_.nodes.back().step_y.back());
    const bool same = last_ok_ && last_t_ == t && std::equal(y, y + kStateSize, last_y_.begin());
    rec_.nodes.back().step_f.push_back(same ? std::optional<StateVector>(last_f_) : std::nullopt);
  }
  bool HandleRoots(double t, double* y, const std::vector<int>& fired) override {
    last_ok_ = false;  // the mode may change: an evaluation before is not of the steps after
    RecordedNode& n = Open(RecordedNode::Kind::kRoot, t, y);
    n.fired = fired;
    const bool restart = run_.HandleRoots(t, y, fired);
    Close(y);
    return restart;
  }
  bool HandleStop(double t, double* y) override {
    last_ok_ = false;
    Open(RecordedNode::Kind::kStop, t, y);
    const bool restart = run_.HandleStop(t, y);
    Close(y);
    return restart;
  }
  void AfterReset(double t, const double* y) override {
    last_ok_ = false;
    run_.AfterReset(t, y);
  }
  void Sample(double t, const double* y) override { run_.Sample(t, y); }
  bool Done() const override { return run_.Done(); }
  Result& result() override { return run_.result(); }

 private:
  static void Copy(const double* y, StateVector& to) { std::copy(y, y + kStateSize, to.begin()); }
  RecordedNode& Open(RecordedNode::Kind kind, double t, const double* y) {
    RecordedNode n;
    n.kind = kind;
    n.t = t;
    n.pre = run_.state();
    Copy(y, n.y_pre);
    n.events_begin = run_.result().events.size();
    rec_.nodes.push_back(std::move(n));
    return rec_.nodes.back();
  }
  /// After the node's reset; a restart (BeforeRestart) overwrites post again.
  void Close(const double* y) {
    RecordedNode& n = rec_.nodes.back();
    n.post = run_.state();
    Copy(y, n.y_post);
    n.events_end = run_.result().events.size();
  }

  RigidRun& run_;
  RunRecording& rec_;
  // The last right-hand side evaluated (for RecordedNode::step_f).
  double last_t_ = 0.0;
  bool last_ok_ = false;
  StateVector last_y_{}, last_f_{};
};

}  // namespace

Result RecordRun(RigidRun& run, RunRecording& recording) {
  recording.nodes.clear();
  RecordingSystem system(run, recording);
  return run.Execute(system);
}

}  // namespace stepsynth
