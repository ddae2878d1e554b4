#include "wristlab/execution/journal.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/csv.hpp"

namespace wristlab {
namespace {

constexpr const char* kMagic = "wristlab-journal 1";

// Strings in a record are written with spaces and newlines escaped so a record stays one line.
std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == ' ') out += "\\s";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out.empty() ? "\\0" : out;
}

std::string unescape(const std::string& s) {
  if (s == "\\0") return {};
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char n = s[++i];
    out += n == 's' ? ' ' : n == 'n' ? '\n' : n;
  }
  return out;
}

double parse_number(const std::string& token, const std::string& where) {
  if (token == "nan") return std::numeric_limits<double>::quiet_NaN();
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != token.size() || token.empty())
    throw InputError(where + ": '" + token + "' is not a number");
  return v;
}

}  // namespace

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string serialize_prediction(const Prediction& p) {
  std::string out = std::to_string(static_cast<int>(p.status));
  auto num = [&](double v) {
    out += ' ';
    if (std::isnan(v)) out += "nan";
    else append_double(out, v);
  };
  for (int i = 0; i < 3; ++i) num(p.posture[i]);
  num(p.delta_ps);
  num(p.cost);
  num(p.pointing_error);
  out += ' ';
  out += escape(p.reason);
  out += ' ';
  out += std::to_string(p.diagnostics.size());
  for (const auto& [k, v] : p.diagnostics) {
    out += ' ';
    out += escape(k);
    num(v);
  }
  // The solver's summary, when there is one: "solver <status> <iterations> <evaluations> <message>".
  if (p.solver) {
    out += " solver " + std::to_string(static_cast<int>(p.solver->status)) + ' ' +
           std::to_string(p.solver->iterations) + ' ' + std::to_string(p.solver->evaluations) + ' ' +
           escape(p.solver->message);
  }
  // The movement, when there is one: "movement <path> <samples>" and per sample t, q, qdot, tau.
  if (const PredictedMovement* m = p.movement.get()) {
    out += " movement ";
    out += to_string(m->path);
    out += ' ';
    out += std::to_string(m->t.size());
    for (std::size_t k = 0; k < m->t.size(); ++k) {
      num(m->t[k]);
      for (const Eigen::Vector3d* v : {&m->q[k], &m->qd[k], &m->tau[k]})
        for (int i = 0; i < 3; ++i) num((*v)[i]);
    }
  }
  // The trials' summary, when there is one: "trials <n> <failed> <times>", per time the UCM sums
  // (ss_ucm, ss_ort, ss_tot, dof), then "<finals>" and each final posture.
  if (const TrialSummary* v = p.variability.get()) {
    out += " trials " + std::to_string(v->trials) + ' ' + std::to_string(v->failed) + ' ' +
           std::to_string(v->series.size());
    for (const UcmSums& s : v->series) {
      num(s.ss_ucm);
      num(s.ss_ort);
      num(s.ss_tot);
      num(s.dof);
    }
    out += ' ' + std::to_string(v->finals.size());
    for (const Eigen::Vector3d& q : v->finals)
      for (int i = 0; i < 3; ++i) num(q[i]);
  }
  return out;
}

Prediction parse_prediction(const std::string& line, const std::string& where) {
  std::istringstream is(line);
  std::string tok;
  auto next = [&]() {
    if (!(is >> tok)) throw InputError(where + ": record ends early");
    return tok;
  };
  Prediction p;
  const double status = parse_number(next(), where);
  if (status != 0 && status != 1 && status != 2) throw InputError(where + ": bad status");
  p.status = static_cast<PredictionStatus>(static_cast<int>(status));
  for (int i = 0; i < 3; ++i) p.posture[i] = parse_number(next(), where);
  p.delta_ps = parse_number(next(), where);
  p.cost = parse_number(next(), where);
  p.pointing_error = parse_number(next(), where);
  p.reason = unescape(next());
  const double n = parse_number(next(), where);
  if (n < 0 || n > 1000 || n != static_cast<int>(n)) throw InputError(where + ": bad diagnostics count");
  for (int i = 0; i < static_cast<int>(n); ++i) {
    const std::string key = unescape(next());
    p.diagnostics[key] = parse_number(next(), where);
  }
  tok.clear();  // a failed extraction leaves it as it was
  is >> tok;
  if (tok == "solver") {
    const auto integer = [&](double lo, double hi, const char* what) {
      const double v = parse_number(next(), where);
      if (!(v >= lo && v <= hi) || v != static_cast<int>(v)) throw InputError(where + ": bad solver " + what);
      return static_cast<int>(v);
    };
    SolverSummary s;
    s.status = static_cast<SolverStatus>(integer(0, 3, "status"));
    s.iterations = integer(0, 2e9, "iterations");
    s.evaluations = integer(0, 2e9, "evaluations");
    s.message = unescape(next());
    p.solver = std::move(s);
    tok.clear();
    is >> tok;
  }
  if (tok == "movement") {
    auto m = std::make_shared<PredictedMovement>();
    const std::string path = next();
    if (path != "free" && path != "minimum_jerk") throw InputError(where + ": bad movement path '" + path + "'");
    m->path = path == "free" ? MovementPath::kFree : MovementPath::kMinimumJerk;
    const double samples = parse_number(next(), where);
    if (samples < 2 || samples > 1e6 || samples != static_cast<int>(samples))
      throw InputError(where + ": bad movement sample count");
    for (int k = 0; k < static_cast<int>(samples); ++k) {
      m->t.push_back(parse_number(next(), where));
      for (std::vector<Eigen::Vector3d>* v : {&m->q, &m->qd, &m->tau}) {
        Eigen::Vector3d x;
        for (int i = 0; i < 3; ++i) x[i] = parse_number(next(), where);
        v->push_back(x);
      }
    }
    p.movement = std::move(m);
    tok.clear();
    is >> tok;
  }
  if (tok == "trials") {
    const auto count = [&](const char* what) {
      const double v = parse_number(next(), where);
      if (!(v >= 0 && v <= 1e7) || v != static_cast<int>(v)) throw InputError(where + ": bad trials " + what);
      return static_cast<int>(v);
    };
    auto v = std::make_shared<TrialSummary>();
    v->trials = count("count");
    v->failed = count("failures");
    v->series.resize(static_cast<std::size_t>(count("time count")));
    for (UcmSums& s : v->series) {
      s.ss_ucm = parse_number(next(), where);
      s.ss_ort = parse_number(next(), where);
      s.ss_tot = parse_number(next(), where);
      s.dof = parse_number(next(), where);
    }
    v->finals.resize(static_cast<std::size_t>(count("final posture count")));
    for (Eigen::Vector3d& q : v->finals)
      for (int i = 0; i < 3; ++i) q[i] = parse_number(next(), where);
    p.variability = std::move(v);
    tok.clear();
    is >> tok;
  }
  if (!tok.empty()) throw InputError(where + ": trailing text '" + tok + "'");
  return p;
}

Journal::Journal(const std::string& path, const std::string& config_fingerprint, bool resume)
    : path_(path) {
  const std::string header = std::string(kMagic) + " " + config_fingerprint;
  if (resume && std::filesystem::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream all;
    all << in.rdbuf();
    const std::string text = all.str();
    // Only whole lines count: a last line without its newline was cut short by a kill.
    const auto last_nl = text.find_last_of('\n');
    const std::size_t keep = last_nl == std::string::npos ? 0 : last_nl + 1;
    std::istringstream lines(text.substr(0, keep));
    std::string line;
    std::getline(lines, line);
    if (line.rfind(kMagic, 0) != 0) throw InputError(path + ":1: not a wristlab journal");
    if (line != header)
      throw InputError(path + ":1: this journal was written for another config (fingerprint " +
                       line.substr(std::min(line.size(), std::strlen(kMagic) + 1)) +
                       ", this config " + config_fingerprint + "); remove it or run without --resume");
    for (std::size_t line_no = 2; std::getline(lines, line); ++line_no) {
      const std::string where = path + ":" + std::to_string(line_no);
      const auto space = line.find(' ');
      if (space == std::string::npos) throw InputError(where + ": malformed record");
      const double index = parse_number(line.substr(0, space), where);
      if (index < 0 || index != static_cast<double>(static_cast<std::size_t>(index)))
        throw InputError(where + ": bad item index");
      finished_[static_cast<std::size_t>(index)] = parse_prediction(line.substr(space + 1), where);
    }
    std::filesystem::resize_file(path, keep);
    file_ = std::fopen(path.c_str(), "a");
  } else {
    std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    file_ = std::fopen(path.c_str(), "w");
    if (file_) {
      std::fprintf(file_, "%s\n", header.c_str());
      std::fflush(file_);
    }
  }
  if (!file_) throw InputError(path + ": cannot open journal: " + std::strerror(errno));
}

Journal::~Journal() {
  if (file_) std::fclose(file_);
}

void Journal::record(std::size_t index, const Prediction& p) {
  const std::string line = std::to_string(index) + " " + serialize_prediction(p) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (!file_) return;
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fflush(file_);  // the record survives a kill of this process
}

void Journal::remove() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace wristlab
