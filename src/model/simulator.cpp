#include "wristlab/model/simulator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/model/dynamics.hpp"
#include "wristlab/model/dynamics_kernel.hpp"
#include "wristlab/model/kinematics.hpp"
#include "wristlab/model/linear_settling.hpp"

namespace wristlab {
namespace {

// The right-hand side's view of the problem, passed to CVODE as user data.
struct Problem {
  const DynamicsModel* model = nullptr;  // built once per run
  const TorqueLaw* torque = nullptr;
  std::string error;  // set when the torque law or dynamics produced a non-finite value
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* prob = static_cast<Problem*>(user_data);
  const sunrealtype* s = N_VGetArrayPointer(y);
  sunrealtype* d = N_VGetArrayPointer(ydot);
  const Eigen::Vector3d q(s[0], s[1], s[2]), qd(s[3], s[4], s[5]);
  const Eigen::Vector3d tau = (*prob->torque)(t, q, qd);
  const Eigen::Vector3d qdd = forward_acceleration(*prob->model, q, qd, tau);
  if (!qdd.allFinite()) {
    std::ostringstream os;
    os << "non-finite acceleration at t = " << t << " s (torque " << tau.transpose() << ")";
    prob->error = os.str();
    return -1;  // unrecoverable
  }
  for (int i = 0; i < 3; ++i) {
    d[i] = qd[i];
    d[i + 3] = qdd[i];
  }
  return 0;
}

// The Jacobian of the right-hand side for a torque law of time alone: d(qd)/d(qd) = I and the
// forward dynamics' d qdd / d(q, qd).
int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector,
             N_Vector, N_Vector) {
  auto* prob = static_cast<Problem*>(user_data);
  const sunrealtype* s = N_VGetArrayPointer(y);
  const Eigen::Vector3d q(s[0], s[1], s[2]), qd(s[3], s[4], s[5]);
  const Eigen::Matrix<double, 3, 6> a =
      forward_acceleration_jacobian(*prob->model, q, qd, (*prob->torque)(t, q, qd));
  if (!a.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
  SUNMatZero(J);
  for (int i = 0; i < 3; ++i) {
    SM_ELEMENT_D(J, i, i + 3) = 1.0;
    for (int j = 0; j < 6; ++j) SM_ELEMENT_D(J, i + 3, j) = a(i, j);
  }
  return 0;
}

// CVodeGetReturnFlagName returns a malloc'ed string that the caller must free.
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "unknown flag";
  std::free(name);
  return out;
}

// CVODE reports errors through this handler; keep the last message for the result.
void error_handler(int, const char* module, const char* function, char* msg, void* data) {
  auto* out = static_cast<std::string*>(data);
  *out = std::string(module) + "." + function + ": " + msg;
}

}  // namespace

struct Simulator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  int method = 0;  // CV_BDF or CV_ADAMS of the current mem
  std::string cvode_message;

  Impl() {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw NumericalError("SUNContext_Create failed");
    y = N_VNew_Serial(6, ctx);
    A = SUNDenseMatrix(6, 6, ctx);
    LS = y && A ? SUNLinSol_Dense(y, A, ctx) : nullptr;
    if (!y || !A || !LS) throw NumericalError("allocating the CVODE vectors and dense solver failed");
  }
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  void check(int flag, const char* call) const {
    if (flag < 0)
      throw NumericalError(std::string(call) + " failed: " + flag_name(flag));
  }

  // (Re)initialises CVODE for a new run; creates the memory on first use or method change.
  void init(int want_method, double t0, Problem* prob, const SimulatorOptions& o) {
    if (mem && method != want_method) CVodeFree(&mem);
    if (!mem) {
      mem = CVodeCreate(want_method, ctx);
      if (!mem) throw NumericalError("CVodeCreate failed");
      method = want_method;
      check(CVodeInit(mem, rhs, t0, y), "CVodeInit");
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      check(CVodeSetErrHandlerFn(mem, error_handler, &cvode_message), "CVodeSetErrHandlerFn");
    } else {
      check(CVodeReInit(mem, t0, y), "CVodeReInit");
    }
    check(CVodeSetUserData(mem, prob), "CVodeSetUserData");
    check(CVodeSStolerances(mem, o.relative_tolerance, o.absolute_tolerance), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem, o.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxStep(mem, o.max_step), "CVodeSetMaxStep");
    check(CVodeSetJacFn(mem, o.jacobian == NewtonMatrix::kExact ? jacobian : nullptr), "CVodeSetJacFn");
  }
};

std::string validate(const SimulatorOptions& o) {
  std::ostringstream os;
  if (!std::isfinite(o.t_start) || !std::isfinite(o.t_end) || !(o.t_end > o.t_start))
    os << "t_end (" << o.t_end << ") must be finite and after t_start (" << o.t_start << ")";
  else if (!(o.output_dt > 0.0) || !std::isfinite(o.output_dt))
    os << "output_dt (" << o.output_dt << ") must be positive";
  else if (!(o.relative_tolerance > 0.0) || o.relative_tolerance >= 1.0)
    os << "relative_tolerance (" << o.relative_tolerance << ") must be in (0, 1)";
  else if (!(o.absolute_tolerance > 0.0))
    os << "absolute_tolerance (" << o.absolute_tolerance << ") must be positive";
  else if (!(o.max_step >= 0.0))
    os << "max_step (" << o.max_step << ") must be >= 0";
  else if (o.max_steps <= 0)
    os << "max_steps (" << o.max_steps << ") must be positive";
  else if (o.settling.enabled && !(o.settling.speed_threshold > 0.0 && o.settling.hold_s >= 0.0))
    os << "settling: speed_threshold must be positive and hold_s >= 0";
  else if (!(o.settling.linear_radius >= 0.0) || !std::isfinite(o.settling.linear_radius))
    os << "settling: linear_radius (" << o.settling.linear_radius << ") must be finite and >= 0";
  else if (o.settling.held_torque && !o.settling.held_torque->allFinite())
    os << "settling: held_torque must be finite";
  return os.str();
}

Simulator::Simulator() : impl_(std::make_unique<Impl>()) {}
Simulator::~Simulator() = default;

SimulationResult Simulator::run(const Parameters& p, const Eigen::Vector3d& q0,
                                const Eigen::Vector3d& qd0, const TorqueLaw& torque,
                                const SimulatorOptions& o) {
  if (const std::string e = validate(o); !e.empty()) throw InputError("simulator options: " + e);
  if (!q0.allFinite() || !qd0.allFinite()) throw InputError("simulator: initial state is not finite");
  Impl& s = *impl_;
  const DynamicsModel model(p);
  Problem prob{&model, &torque, {}};
  sunrealtype* y = N_VGetArrayPointer(s.y);
  for (int i = 0; i < 3; ++i) {
    y[i] = q0[i];
    y[i + 3] = qd0[i];
  }
  s.cvode_message.clear();
  s.init(o.method == IntegrationMethod::kBdf ? CV_BDF : CV_ADAMS, o.t_start, &prob, o);

  std::vector<double> breaks;
  for (double b : o.breakpoints)
    if (b > o.t_start && b < o.t_end) breaks.push_back(b);
  std::sort(breaks.begin(), breaks.end());
  breaks.push_back(o.t_end);
  std::size_t next_break = 0;
  CVodeSetStopTime(s.mem, breaks[0]);

  SimulationResult r;
  const auto n_out = static_cast<std::size_t>(std::floor((o.t_end - o.t_start) / o.output_dt + 1e-9));
  r.t.reserve(n_out + 2);
  r.q.reserve(n_out + 2);
  r.qd.reserve(n_out + 2);
  auto record = [&](double t, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
    r.t.push_back(t);
    r.q.push_back(q);
    r.qd.push_back(qd);
  };
  record(o.t_start, q0, qd0);

  // Integrates to tout, across breakpoints; on failure sets the status and message.
  auto integrate_to = [&](double tout) {
    double t = r.t.back();
    while (t < tout - 1e-14) {
      const int flag = CVode(s.mem, tout, s.y, &t, CV_NORMAL);
      if (flag < 0) {
        std::ostringstream os;
        os << "integrator failed at t = " << t << " s: " << flag_name(flag);
        if (!prob.error.empty()) os << " (" << prob.error << ")";
        else if (!s.cvode_message.empty()) os << " (" << s.cvode_message << ")";
        r.status = SimulationStatus::kFailed;
        r.message = os.str();
        return;
      }
      if (flag == CV_TSTOP_RETURN && next_break + 1 < breaks.size()) {
        // Restart at the breakpoint so that no step straddles it.
        ++next_break;
        long steps = 0, nfe = 0;  // ReInit clears the counters: keep them
        CVodeGetNumSteps(s.mem, &steps);
        CVodeGetNumRhsEvals(s.mem, &nfe);
        r.steps += steps;
        r.rhs_evaluations += nfe;
        CVodeReInit(s.mem, t, s.y);
        CVodeSetStopTime(s.mem, breaks[next_break]);
      }
    }
  };

  // The linear settling: tried once, at the first sample of the held torque, and in use from
  // the first sample whose reach is within linear_radius.
  const bool may_linearize =
      o.settling.enabled && o.settling.held_torque && o.settling.linear_radius > 0.0;
  std::optional<LinearSettling> linear;
  bool linear_tried = false, linear_on = false;

  double rest_since = -1.0;
  r.status = SimulationStatus::kReachedEnd;
  for (std::size_t k = 1; k <= n_out + 1; ++k) {
    double tout = k <= n_out ? o.t_start + static_cast<double>(k) * o.output_dt : o.t_end;
    if (k == n_out + 1 && o.t_end - r.t.back() < 1e-12) break;  // t_end already recorded
    tout = std::min(tout, o.t_end);
    if (linear_on) {
      Eigen::Vector3d q = r.q.back(), qd = r.qd.back();
      linear->advance(q, qd, tout - r.t.back());
      record(tout, q, qd);
    } else {
      integrate_to(tout);
      if (r.status == SimulationStatus::kFailed) break;
      record(tout, Eigen::Vector3d(y[0], y[1], y[2]), Eigen::Vector3d(y[3], y[4], y[5]));
    }
    if (o.settling.enabled && tout >= o.settling.not_before_s) {
      if (may_linearize && !linear_on) {
        if (!linear_tried) {
          linear = linear_settling(model, *o.settling.held_torque, r.q.back(), o.output_dt);
          linear_tried = true;
        }
        if (linear && linear->reach(r.q.back(), r.qd.back()) <= o.settling.linear_radius) {
          linear_on = true;
          r.linear_from = tout;
        }
      }
      const bool at_rest = angular_speed(r.q.back(), r.qd.back()) < o.settling.speed_threshold;
      if (!at_rest) rest_since = -1.0;
      else if (rest_since < 0.0) rest_since = tout;
      if (at_rest && tout - rest_since >= o.settling.hold_s) {
        r.status = SimulationStatus::kSettled;
        break;
      }
    }
  }
  long steps = 0, nfe = 0;
  CVodeGetNumSteps(s.mem, &steps);
  CVodeGetNumRhsEvals(s.mem, &nfe);
  r.steps += steps;
  r.rhs_evaluations += nfe;
  return r;
}

SimulationResult simulate(const Parameters& p, const Eigen::Vector3d& q0,
                          const Eigen::Vector3d& qd0, const TorqueLaw& torque,
                          const SimulatorOptions& options) {
  Simulator sim;
  return sim.run(p, q0, qd0, torque, options);
}

}  // namespace wristlab
