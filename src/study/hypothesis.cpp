#include "wristlab/study/hypothesis.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "wristlab/common/error.hpp"

namespace wristlab {
namespace {

std::vector<HypothesisInfo>& registry() {
  static std::vector<HypothesisInfo> r;  // filled during static initialisation only
  return r;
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

RegisterHypothesis::RegisterHypothesis(std::string name, std::string description,
                                       HypothesisFactory factory) {
  for (const HypothesisInfo& h : registry()) {
    if (h.name == name) {
      std::fprintf(stderr, "wristlab: hypothesis '%s' is registered twice\n", name.c_str());
      std::abort();
    }
  }
  registry().push_back({std::move(name), std::move(description), std::move(factory)});
}

std::vector<HypothesisInfo> registered_hypotheses() {
  std::vector<HypothesisInfo> out = registry();
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name, TomlOptions& options) {
  for (const HypothesisInfo& h : registry()) {
    if (h.name != name) continue;
    std::unique_ptr<Hypothesis> made = h.factory(options);
    options.finish();
    return made;
  }
  std::string valid;
  for (const HypothesisInfo& h : registered_hypotheses()) valid += (valid.empty() ? "" : ", ") + h.name;
  throw InputError("unknown hypothesis '" + name + "' (registered: " + valid + ")");
}

std::unique_ptr<Hypothesis> make_hypothesis(const std::string& name) {
  TomlOptions none(nullptr, "<defaults>", "hypotheses." + name);
  return make_hypothesis(name, none);
}

}  // namespace wristlab
