#include "wristlab/recordings/torque_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <thread>

#include "wristlab/common/error.hpp"
#include "wristlab/io/atomic_file.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

constexpr double kFastDuration_s = 0.25;  // Section 2.3.1: "durations less than 250 ms"

// The planned movement whose interval holds time t, or -1.
int planned_at(const std::vector<PlannedMovement>& plan, double t) {
  auto it = std::upper_bound(plan.begin(), plan.end(), t,
                             [](double v, const PlannedMovement& m) { return v < m.start_s; });
  if (it == plan.begin()) return -1;
  --it;
  if (t <= it->start_s + it->duration_s) return static_cast<int>(it - plan.begin());
  return -1;
}

// A quantity of a movement: an element's magnitude or a ratio.
using Getter = double (*)(const MovementTorques&);
struct Quantity {
  const char* name;
  Getter get;
};
const Quantity kElements[4] = {{"inertia", [](const MovementTorques& t) { return t.M[kInertia]; }},
                               {"damping", [](const MovementTorques& t) { return t.M[kDamping]; }},
                               {"stiffness", [](const MovementTorques& t) { return t.M[kStiffness]; }},
                               {"gravity", [](const MovementTorques& t) { return t.M[kGravity]; }}};
const Quantity kRatios[kRatioCount] = {{"all", [](const MovementTorques& t) { return t.R; }},
                                       {"inertia", [](const MovementTorques& t) { return t.R_element[0]; }},
                                       {"damping", [](const MovementTorques& t) { return t.R_element[1]; }},
                                       {"stiffness", [](const MovementTorques& t) { return t.R_element[2]; }}};

std::vector<double> collect(const std::vector<const MovementRecord*>& ms, Getter g) {
  std::vector<double> v;
  v.reserve(ms.size());
  for (const MovementRecord* m : ms) v.push_back(g(m->torques));
  return v;
}

MovementGroup group_of(const std::vector<const MovementRecord*>& ms) {
  MovementGroup g;
  g.count = ms.size();
  for (int e = 0; e < 4; ++e) g.elements[static_cast<std::size_t>(e)] = describe(collect(ms, kElements[e].get));
  for (int k = 0; k < kRatioCount; ++k) g.ratios[static_cast<std::size_t>(k)] = describe(collect(ms, kRatios[k].get));
  for (std::size_t a = 0; a < kApproximationCount; ++a) {
    std::vector<double> mean, max;
    for (const MovementRecord* m : ms) {
      mean.push_back(m->torques.error[a].mean_pct);
      max.push_back(m->torques.error[a].max_pct);
    }
    g.mean_error_pct[a] = describe(mean);
    g.max_error_pct[a] = describe(max);
  }
  return g;
}

// Mixed two-way ANOVA of quantities (fixed) x subject (random), and each adjacent pair of the
// given ordering on its own.
OrderingTest ordering_test(const std::vector<MovementRecord>& ms, const std::vector<std::string>& subjects,
                           const std::vector<Quantity>& order) {
  auto cells_for = [&](const std::vector<Quantity>& qs) {
    std::vector<std::vector<std::vector<double>>> cells(
        qs.size(), std::vector<std::vector<double>>(subjects.size()));
    std::map<std::string, std::size_t> index;
    for (std::size_t j = 0; j < subjects.size(); ++j) index[subjects[j]] = j;
    for (const MovementRecord& m : ms) {
      const auto it = index.find(m.subject);
      if (it == index.end()) continue;
      for (std::size_t i = 0; i < qs.size(); ++i) cells[i][it->second].push_back(qs[i].get(m.torques));
    }
    // Subjects without movements are left out.
    for (auto& level : cells)
      level.erase(std::remove_if(level.begin(), level.end(),
                                 [](const std::vector<double>& c) { return c.empty(); }),
                  level.end());
    return cells;
  };
  OrderingTest out;
  out.anova = mixed_two_way_anova(cells_for(order));
  for (const Quantity& q : order) out.levels.push_back(q.name);
  for (std::size_t i = 0; i + 1 < order.size(); ++i) {
    const auto cells = cells_for({order[i], order[i + 1]});
    PairwiseTest p;
    p.anova = mixed_two_way_anova(cells);
    double diff = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < cells[0].size(); ++j)
      for (std::size_t k = 0; k < cells[0][j].size(); ++k, ++n) diff += cells[0][j][k] - cells[1][j][k];
    p.greater = order[i].name;
    p.smaller = order[i + 1].name;
    p.mean_difference = n ? diff / static_cast<double>(n) : 0.0;
    p.holds = n > 0 && diff > 0.0;
    out.pairwise.push_back(std::move(p));
  }
  return out;
}

}  // namespace

const char* ratio_name(int ratio) { return kRatios[ratio].name; }

std::uint64_t session_seed(std::uint64_t seed, std::size_t index, int session) {
  // SplitMix64 of a combination: independent streams per subject and session.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (2 * index + static_cast<std::uint64_t>(session) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<SyntheticSession> synthesize_subject(const TorqueStudyConfig& c, std::size_t index) {
  std::vector<SyntheticSession> out;
  out.push_back(synthesize_session(c.protocol, "comfortable", c.protocol.comfortable_duration_s,
                                   session_seed(c.protocol.seed, index, 0)));
  out.push_back(synthesize_session(c.protocol, "fast", c.protocol.fast_duration_s,
                                   session_seed(c.protocol.seed, index, 1)));
  return out;
}

std::vector<MovementRecord> analyze_subject(const SubjectSpec& subject,
                                            const std::vector<SubjectRecording>& recordings,
                                            const SignalOptions& options) {
  static const std::vector<StarTarget> targets = star_targets();
  std::vector<MovementRecord> out;
  for (const SubjectRecording& r : recordings) {
    const ProcessedSignals s = process_joint_angles(r.recording.time, r.recording.q, options);
    const std::vector<MovementSegment> segments = detect_movements(s.time, s.speed, options);
    for (const MovementSegment& seg : segments) {
      MovementRecord m;
      m.subject = subject.name;
      m.recording = r.label;
      m.speed = r.speed;
      if (!r.plan.empty()) {
        const int k = planned_at(r.plan, s.time[seg.peak]);
        if (k >= 0) {
          const PlannedMovement& pm = r.plan[static_cast<std::size_t>(k)];
          const StarTarget& t = targets[static_cast<std::size_t>(pm.target)];
          m.target = t.name;
          m.category = t.category;
          m.direction = pm.outbound ? "out" : "in";
        }
      }
      m.torques = analyze_movement(subject.parameters, s, seg);
      out.push_back(std::move(m));
    }
  }
  return out;
}

TorqueStudyResult run_torque_study(const TorqueStudyConfig& c) {
  const std::size_t n = c.subjects.size();
  std::vector<std::vector<MovementRecord>> per_subject(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<double> input_seconds(n, 0.0);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        const auto t_input = std::chrono::steady_clock::now();
        std::vector<SubjectRecording> recs;
        if (c.synthetic) {
          for (SyntheticSession& s : synthesize_subject(c, i))
            recs.push_back({s.speed, std::move(s.recording), std::move(s.plan), s.speed});
        } else {
          for (const std::string& path : c.subjects[i].recordings)
            recs.push_back({fs::path(path).filename().string(), read_recording(path, c.recording), {}, ""});
        }
        input_seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_input).count();
        per_subject[i] = analyze_subject(c.subjects[i], recs, c.signal);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  unsigned threads = c.header.threads > 0 ? static_cast<unsigned>(c.header.threads) : std::thread::hardware_concurrency();
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n)));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  TorqueStudyResult r;
  r.analysis_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (double v : input_seconds) r.input_seconds += v;
  r.threads = threads;
  for (auto& v : per_subject)
    for (auto& m : v) r.movements.push_back(std::move(m));
  std::vector<std::string> names;
  for (const SubjectSpec& s : c.subjects) names.push_back(s.name);
  r.summary = summarize_movements(r.movements, names);
  return r;
}

TorqueSummary summarize_movements(const std::vector<MovementRecord>& ms,
                                  const std::vector<std::string>& subject_names) {
  TorqueSummary s;
  std::vector<const MovementRecord*> all;
  for (const MovementRecord& m : ms) all.push_back(&m);
  s.movement_count = ms.size();
  s.all = group_of(all);
  for (const MovementRecord& m : ms)
    for (std::size_t a = 0; a < kApproximationCount; ++a)
      s.largest_max_error_pct[a] = std::max(s.largest_max_error_pct[a], m.torques.error[a].max_pct);
  // By target category (Figure 2-3) and by session.
  std::map<std::string, std::vector<const MovementRecord*>> by_category, by_speed;
  for (const MovementRecord& m : ms) {
    if (!m.category.empty()) by_category[m.category].push_back(&m);
    if (!m.speed.empty()) by_speed[m.speed].push_back(&m);
  }
  for (const auto& [name, v] : by_category) s.categories[name] = group_of(v);
  for (const auto& [name, v] : by_speed) s.speeds[name] = group_of(v);
  // By duration (Figures 2-2, 2-4): bins of 0.1 s.
  std::map<int, std::vector<const MovementRecord*>> bins;
  for (const MovementRecord& m : ms) bins[static_cast<int>(std::floor(m.torques.duration_s / 0.1))].push_back(&m);
  for (const auto& [b, v] : bins) s.durations.push_back({0.1 * b, 0.1 * (b + 1), group_of(v)});
  // Shares of the fastest movements (Section 2.3.1: inertia <= 15 %, damping <= 25 %).
  std::vector<double> inertia_share, damping_share;
  for (const MovementRecord& m : ms) {
    if (m.torques.duration_s >= kFastDuration_s) continue;
    const auto& M = m.torques.M;
    const double sum = M[0] + M[1] + M[2] + M[3];
    if (sum <= 0.0) continue;
    inertia_share.push_back(100.0 * M[kInertia] / sum);
    damping_share.push_back(100.0 * M[kDamping] / sum);
  }
  auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  s.fast = {kFastDuration_s, inertia_share.size(), describe(inertia_share).mean, max_of(inertia_share),
            describe(damping_share).mean, max_of(damping_share)};
  // Section 2.2.3's tests: element fixed x subject random, in the thesis's orders.
  const std::vector<Quantity> elements{kElements[kGravity], kElements[kStiffness], kElements[kDamping],
                                       kElements[kInertia]};
  s.element_order = ordering_test(ms, subject_names, elements);
  s.ratio_order = ordering_test(ms, subject_names,
                                {kRatios[kRatioStiffness], kRatios[kRatioDamping], kRatios[kRatioInertia]});
  std::vector<MovementRecord> ps_only;
  for (const MovementRecord& m : ms)
    if (m.category == "PS") ps_only.push_back(m);
  if (!ps_only.empty()) s.element_order_pure_ps = ordering_test(ps_only, subject_names, elements);
  return s;
}

std::vector<std::string> write_synthetic_recordings(const TorqueStudyConfig& c, const std::string& dir) {
  if (!c.synthetic) throw InputError(c.source + ": no [synthetic] table: nothing to synthesize");
  std::vector<std::string> written;
  for (std::size_t i = 0; i < c.subjects.size(); ++i) {
    int k = 0;
    for (const SyntheticSession& s : synthesize_subject(c, i)) {
      const std::string path = (fs::path(dir) / (c.subjects[i].name + "-" + s.speed + ".csv")).string();
      write_file_atomically(path, [&](std::ostream& o) {
        if (c.synthetic_format == RecordingFormat::kOrientations)
          write_orientation_recording(o, orientations_for_session(s, c.protocol, session_seed(c.protocol.seed + 1, i, k)));
        else
          write_joint_recording(o, s.recording, AngleUnit::kRadians);
      });
      written.push_back(path);
      ++k;
    }
  }
  return written;
}

}  // namespace wristlab
