#include "wristlab/study/hypothesis.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "wristlab/common/error.hpp"

namespace wristlab {

Prediction Hypothesis::predict_with_movement(const Parameters& params, const Target& target) const {
  Prediction p = predict(params, target);
  if (p.status != PredictionStatus::kFailed)
    if (std::optional<PredictedMovement> m = movement(params, target, p))
      p.movement = std::make_shared<const PredictedMovement>(std::move(*m));
  return p;
}

namespace {

// A registered hypothesis, and whether it was registered while the program ran.
struct Entry {
  HypothesisInfo info;
  bool at_runtime = false;
};

// Filled during static initialisation (RegisterHypothesis) and by register_hypothesis();
// every access after start-up holds registry_mutex().
std::vector<Entry>& registry() {
  static std::vector<Entry> r;
  return r;
}
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

Entry* find_entry(const std::string& name) {
  for (Entry& e : registry())
    if (e.info.name == name) return &e;
  return nullptr;
}

std::vector<HypothesisInfo> sorted_infos() {
  std::vector<HypothesisInfo> out;
  for (const Entry& e : registry()) out.push_back(e.info);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

}  // namespace

const char* to_string(PredictionStatus s) {
  switch (s) {
    case PredictionStatus::kOk: return "ok";
    case PredictionStatus::kWarning: return "warning";
    case PredictionStatus::kFailed: return "failed";
  }
  return "failed";
}

RegisterHypothesis::RegisterHypothesis(HypothesisInfo info) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  if (find_entry(info.name)) {
    std::fprintf(stderr, "wristlab: hypothesis '%s' is registered twice\n", info.name.c_str());
    std::abort();
  }
  registry().push_back({std::move(info), false});
}

void register_hypothesis(HypothesisInfo info, bool replace) {
  if (info.name.empty()) throw InputError("a hypothesis needs a name");
  if (!info.build) throw InputError("hypothesis '" + info.name + "' needs a builder");
  if (!info.option_rows) info.option_rows = [] { return std::vector<OptionRow>{}; };
  std::lock_guard<std::mutex> lock(registry_mutex());
  Entry* e = find_entry(info.name);
  if (!e) {
    registry().push_back({std::move(info), true});
    return;
  }
  if (!replace || !e->at_runtime)
    throw InputError("hypothesis '" + info.name + "' is already registered" +
                     (e->at_runtime ? " (pass replace to register it again)" : " (a built-in one)"));
  e->info = std::move(info);
}

std::vector<HypothesisInfo> registered_hypotheses() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  return sorted_infos();
}

BuiltHypothesis build_hypothesis(const std::string& name, TomlOptions& options) {
  HypothesisBuilder build;
  std::string valid;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (const Entry* e = find_entry(name)) {
      build = e->info.build;
    } else {
      for (const HypothesisInfo& h : sorted_infos()) valid += (valid.empty() ? "" : ", ") + h.name;
    }
  }
  if (!build) throw InputError("unknown hypothesis '" + name + "' (registered: " + valid + ")");
  BuiltHypothesis built = build(options);
  options.finish();
  return built;
}

std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name, TomlOptions& options) {
  return build_hypothesis(name, options).hypothesis;
}

std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name) {
  TomlOptions none(nullptr, "<defaults>", "hypotheses." + name);
  return make_hypothesis(name, none);
}

}  // namespace wristlab
