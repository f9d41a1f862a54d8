#include "designer/optimizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <sstream>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "core/options_validity.hpp"

namespace beltlab::designer {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every evaluation of the problem goes through here: the free variables are mapped into the full
// design vector, objective and constraints are evaluated together (NLopt asks for them in separate
// callbacks at the same point; the last point is cached), and the best feasible and the least
// violating points seen so far are kept.
class Evaluator {
 public:
  Evaluator(const OptimizationProblem& p, const OptimizerOptions& o) : p_(p), o_(o) {
    for (std::size_t j = 0; j < p.variables.size(); ++j) {
      const auto& v = p.variables[j];
      full_.push_back(v.fixed ? *v.fixed : 0.5 * (v.lower + v.upper));
      if (!v.fixed) free_.push_back(j);
    }
  }

  std::size_t n_free() const { return free_.size(); }
  std::size_t n_con() const { return p_.constraints.size(); }
  const std::vector<std::size_t>& free_indices() const { return free_; }

  std::vector<double> full(const double* xf) const {
    std::vector<double> x = full_;
    for (std::size_t k = 0; k < free_.size(); ++k) x[free_[k]] = xf[k];
    return x;
  }
  std::vector<double> free_part(const std::vector<double>& x) const {
    std::vector<double> xf(free_.size());
    for (std::size_t k = 0; k < free_.size(); ++k) xf[k] = x[free_[k]];
    return xf;
  }
  double lower(std::size_t k) const { return p_.variables[free_[k]].lower; }
  double upper(std::size_t k) const { return p_.variables[free_[k]].upper; }

  struct Point {
    std::vector<double> xf;
    double f = kInf;
    std::vector<double> g;    // unscaled
    double violation = kInf;  // max_i (g_i / s_i)+
  };

  // f and g at the free vector xf (cached for the last point).
  const Point& evaluate(const double* xf) {
    if (have_last_ && std::equal(xf, xf + free_.size(), last_.xf.begin())) return last_;
    const std::vector<double> x = full(xf);
    Point pt;
    pt.xf.assign(xf, xf + free_.size());
    pt.f = p_.objective.value(x);
    pt.g.resize(n_con());
    pt.violation = 0;
    for (std::size_t i = 0; i < n_con(); ++i) {
      pt.g[i] = p_.constraints[i].value(x);
      pt.violation = std::max(pt.violation, pt.g[i] / p_.constraints[i].scale);
    }
    if (!std::isfinite(pt.f) || std::isnan(pt.violation))
      throw InstabilityError("optimizer: the objective '" + p_.objective.name +
                             "' or a constraint is not finite at " + describe(x));
    ++evaluations_;
    last_ = pt;
    have_last_ = true;
    if (pt.violation <= o_.feasibility_tolerance && pt.f < best_feasible_.f) best_feasible_ = pt;
    if (pt.violation < least_violating_.violation ||
        (pt.violation == least_violating_.violation && pt.f < least_violating_.f))
      least_violating_ = pt;
    return last_;
  }

  // Gradient of a function of the full vector with respect to all variables (fixed ones too):
  // analytic where given, else central differences (one-sided at a bound).
  std::vector<double> full_gradient(const NamedFunction& fn, const std::vector<double>& x) {
    std::vector<double> grad(x.size(), 0.0);
    if (fn.gradient) {
      fn.gradient(x, grad);
      return grad;
    }
    used_fd_ = true;
    for (std::size_t j = 0; j < x.size(); ++j) {
      const auto& v = p_.variables[j];
      const double range = v.upper - v.lower;
      const double h =
          o_.finite_difference_step_rel * (range > 0 ? range : std::max(1.0, std::abs(x[j])));
      std::vector<double> xp = x, xm = x;
      xp[j] = v.fixed ? x[j] + h : std::min(x[j] + h, v.upper);
      xm[j] = v.fixed ? x[j] - h : std::max(x[j] - h, v.lower);
      grad[j] = (fn.value(xp) - fn.value(xm)) / (xp[j] - xm[j]);
    }
    return grad;
  }
  std::vector<double> free_gradient(const NamedFunction& fn, const double* xf) {
    const std::vector<double> x = full(xf);
    const std::vector<double> g = full_gradient(fn, x);
    return free_part(g);
  }

  std::string describe(const std::vector<double>& x) const {
    std::ostringstream os;
    for (std::size_t j = 0; j < x.size(); ++j)
      os << (j ? ", " : "") << p_.variables[j].name << " = " << x[j];
    return os.str();
  }

  const OptimizationProblem& problem() const { return p_; }
  const OptimizerOptions& options() const { return o_; }
  const Point& best_feasible() const { return best_feasible_; }
  const Point& least_violating() const { return least_violating_; }
  bool has_feasible() const { return std::isfinite(best_feasible_.f); }
  int evaluations() const { return evaluations_; }
  bool used_finite_differences() const { return used_fd_; }

  // An exception from the caller's functions, kept while NLopt unwinds (NLopt would turn it into
  // its own "nlopt failure" and lose the message).
  std::exception_ptr pending;

 private:
  const OptimizationProblem& p_;
  const OptimizerOptions& o_;
  std::vector<double> full_;
  std::vector<std::size_t> free_;
  Point last_;
  bool have_last_ = false;
  Point best_feasible_, least_violating_;
  int evaluations_ = 0;
  bool used_fd_ = false;
};

struct Callback {
  Evaluator* ev;
  nlopt::opt* opt;
};

double objective_callback(unsigned n, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    const double scale = cb->ev->problem().objective.scale;
    const double f = cb->ev->evaluate(x).f / scale;
    if (grad) {
      const auto g = cb->ev->free_gradient(cb->ev->problem().objective, x);
      for (unsigned k = 0; k < n; ++k) grad[k] = g[k] / scale;
    }
    return f;
  } catch (...) {
    cb->ev->pending = std::current_exception();
    cb->opt->force_stop();
    return 0;
  }
}

void constraints_callback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                          void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    const auto& pt = cb->ev->evaluate(x);
    const auto& cons = cb->ev->problem().constraints;
    for (unsigned i = 0; i < m; ++i) result[i] = pt.g[i] / cons[i].scale;
    if (grad)
      for (unsigned i = 0; i < m; ++i) {
        const auto g = cb->ev->free_gradient(cons[i], x);
        for (unsigned k = 0; k < n; ++k) grad[i * n + k] = g[k] / cons[i].scale;
      }
  } catch (...) {
    cb->ev->pending = std::current_exception();
    cb->opt->force_stop();
    for (unsigned i = 0; i < m; ++i) result[i] = 0;
  }
}

// NLopt's result codes (nlopt.h): the failures -1 (FAILURE), -2, ..., -5 and the successes
// 1 (SUCCESS), 2, ..., 6, each list in the order of its codes.
constexpr const char* kFailures[] = {"failure", "invalid arguments", "out of memory",
                                     "roundoff limited", "forced stop"};
constexpr const char* kSuccesses[] = {"success",      "stopval reached", "ftol reached",
                                      "xtol reached", "maxeval reached", "maxtime reached"};
static_assert(nlopt::FAILURE == -1 && std::ssize(kFailures) == -1 - nlopt::NUM_FAILURES);
static_assert(nlopt::SUCCESS == 1 && std::ssize(kSuccesses) == nlopt::NUM_RESULTS - 1);

const char* result_name(nlopt::result r) {
  const int code = r;
  return code < 0 ? name_of(-code - 1, kFailures, "failure")
                  : name_of(code - 1, kSuccesses, "failure");
}

// One NLopt run on the evaluator's problem; NLopt's exceptions end the run with their result
// code (the evaluator has kept every point), the caller's own exceptions are rethrown.
nlopt::result run_nlopt(nlopt::opt& opt, Evaluator& ev, std::vector<double>& x) {
  Callback cb{&ev, &opt};
  opt.set_min_objective(objective_callback, &cb);
  if (ev.n_con() > 0)
    opt.add_inequality_mconstraint(
        constraints_callback, &cb,
        std::vector<double>(ev.n_con(), ev.options().feasibility_tolerance));
  nlopt::result r = nlopt::FAILURE;
  double f = 0;
  try {
    r = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    r = nlopt::FORCED_STOP;
  } catch (const std::bad_alloc&) {
    r = nlopt::OUT_OF_MEMORY;
  } catch (const std::invalid_argument&) {
    r = nlopt::INVALID_ARGS;
  } catch (const std::runtime_error&) {
    r = nlopt::FAILURE;
  }
  if (ev.pending) std::rethrow_exception(ev.pending);
  return r;
}

void set_bounds(nlopt::opt& opt, const Evaluator& ev) {
  std::vector<double> lb(ev.n_free()), ub(ev.n_free()), step(ev.n_free());
  for (std::size_t k = 0; k < ev.n_free(); ++k) {
    lb[k] = ev.lower(k);
    ub[k] = ev.upper(k);
    step[k] = 0.1 * (ub[k] - lb[k]);
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_initial_step(step);
}

nlopt::algorithm local_algorithm(LocalStage s) {
  switch (s) {
    case LocalStage::kSlsqp:
      return nlopt::LD_SLSQP;
    case LocalStage::kMma:
      return nlopt::LD_MMA;
    default:
      return nlopt::LN_COBYLA;
  }
}

// The Halton sequence's radical inverse of index i in a prime base.
double radical_inverse(unsigned long i, unsigned base) {
  double f = 1, r = 0;
  while (i > 0) {
    f /= base;
    r += f * (i % base);
    i /= base;
  }
  return r;
}

constexpr unsigned kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41,
                                43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97};

// Halton points in the free box, shifted modulo 1 by a random vector from the seed (Cranley &
// Patterson 1976): a low-discrepancy set that the seed changes.
std::vector<std::vector<double>> halton_points(const Evaluator& ev, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> shift(ev.n_free());
  for (auto& s : shift) s = u(rng);
  std::vector<std::vector<double>> pts;
  for (int i = 1; i <= count; ++i) {
    std::vector<double> x(ev.n_free());
    for (std::size_t k = 0; k < ev.n_free(); ++k) {
      double q = radical_inverse(static_cast<unsigned long>(i), kPrimes[k]) + shift[k];
      q -= std::floor(q);
      x[k] = ev.lower(k) + q * (ev.upper(k) - ev.lower(k));
    }
    pts.push_back(x);
  }
  return pts;
}

// Merit for ranking candidate starts: feasible points by objective, then infeasible ones by
// violation.
bool better_start(const Evaluator::Point& a, const Evaluator::Point& b, double tol) {
  const bool fa = a.violation <= tol, fb = b.violation <= tol;
  if (fa != fb) return fa;
  if (fa) return a.f < b.f;
  return a.violation < b.violation;
}

// Phase I: min t subject to g_i(x) / s_i <= t over (x, t), by COBYLA from xf0. Returns NLopt's
// result; the evaluator keeps the least violating point.
void minimise_violation(Evaluator& ev, const std::vector<double>& xf0) {
  const std::size_t n = ev.n_free();
  struct Data {
    Evaluator* ev;
    nlopt::opt* opt;
  };
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(n + 1));
  Data d{&ev, &opt};
  std::vector<double> lb(n + 1), ub(n + 1), step(n + 1), x(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    lb[k] = ev.lower(k);
    ub[k] = ev.upper(k);
    step[k] = 0.1 * (ub[k] - lb[k]);
    x[k] = xf0[k];
  }
  const auto& start = ev.evaluate(xf0.data());
  x[n] = start.violation;
  lb[n] = -kInf;
  ub[n] = kInf;
  step[n] = std::max(0.1 * std::abs(start.violation), 1e-3);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_initial_step(step);
  opt.set_min_objective([](unsigned nn, const double* xx, double*, void*) { return xx[nn - 1]; },
                        nullptr);
  opt.add_inequality_mconstraint(
      [](unsigned m, double* result, unsigned nn, const double* xx, double*, void* data) {
        auto* dd = static_cast<Data*>(data);
        try {
          const auto& pt = dd->ev->evaluate(xx);
          const auto& cons = dd->ev->problem().constraints;
          for (unsigned i = 0; i < m; ++i) result[i] = pt.g[i] / cons[i].scale - xx[nn - 1];
        } catch (...) {
          dd->ev->pending = std::current_exception();
          dd->opt->force_stop();
          for (unsigned i = 0; i < m; ++i) result[i] = 0;
        }
      },
      &d, std::vector<double>(ev.n_con(), 0.1 * ev.options().feasibility_tolerance));
  opt.set_maxeval(ev.options().local_max_evaluations);
  opt.set_xtol_rel(ev.options().x_tolerance_rel);
  // Stop as soon as the problem is feasible: the local stage takes over from there.
  opt.set_stopval(-ev.options().feasibility_tolerance);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
    // round-off, forced stop or failure: the evaluator has kept the least violating point
  }
  if (ev.pending) std::rethrow_exception(ev.pending);
}

// Multipliers, active sets and sensitivities at the full point x (see optimizer.hpp).
void kkt_analysis(Evaluator& ev, const std::vector<double>& x, OptimizerSummary& s) {
  const auto& p = ev.problem();
  const auto& o = ev.options();
  const auto& free = ev.free_indices();
  const std::size_t nf = free.size();
  const std::vector<double> gf = ev.full_gradient(p.objective, x);
  std::vector<std::vector<double>> gg(p.constraints.size());
  std::vector<std::size_t> active_con;
  for (std::size_t i = 0; i < p.constraints.size(); ++i) {
    auto& c = s.constraints[i];
    c.active = std::abs(c.scaled_value) <= o.active_tolerance;
    if (c.active) {
      gg[i] = ev.full_gradient(p.constraints[i], x);
      active_con.push_back(i);
    }
  }
  struct ActiveBound {
    std::size_t k;  // index among the free variables
    double sign;    // +1: x <= upper (gradient +e), -1: lower <= x (gradient -e)
  };
  std::vector<ActiveBound> active_bounds;
  for (std::size_t k = 0; k < nf; ++k) {
    auto& v = s.variables[free[k]];
    const double range = p.variables[free[k]].upper - p.variables[free[k]].lower;
    v.at_lower = x[free[k]] - p.variables[free[k]].lower <= o.active_tolerance * range;
    v.at_upper =
        !v.at_lower && p.variables[free[k]].upper - x[free[k]] <= o.active_tolerance * range;
    if (v.at_lower) active_bounds.push_back({k, -1});
    if (v.at_upper) active_bounds.push_back({k, +1});
  }
  const std::size_t na = active_con.size() + active_bounds.size();
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(na));
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(nf));
  for (std::size_t k = 0; k < nf; ++k) rhs[static_cast<Eigen::Index>(k)] = -gf[free[k]];
  if (na > 0 && nf > 0) {
    Eigen::MatrixXd A =
        Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(na));
    for (std::size_t c = 0; c < active_con.size(); ++c)
      for (std::size_t k = 0; k < nf; ++k)
        A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = gg[active_con[c]][free[k]];
    for (std::size_t b = 0; b < active_bounds.size(); ++b)
      A(static_cast<Eigen::Index>(active_bounds[b].k),
        static_cast<Eigen::Index>(active_con.size() + b)) = active_bounds[b].sign;
    lambda = A.completeOrthogonalDecomposition().solve(rhs);
  }
  // Residual of stationarity, grad f + sum lambda grad g, in units of the objective's scale across
  // each free variable's range.
  Eigen::VectorXd resid = -rhs;
  for (std::size_t c = 0; c < active_con.size(); ++c)
    for (std::size_t k = 0; k < nf; ++k)
      resid[static_cast<Eigen::Index>(k)] +=
          lambda[static_cast<Eigen::Index>(c)] * gg[active_con[c]][free[k]];
  for (std::size_t b = 0; b < active_bounds.size(); ++b)
    resid[static_cast<Eigen::Index>(active_bounds[b].k)] +=
        lambda[static_cast<Eigen::Index>(active_con.size() + b)] * active_bounds[b].sign;
  for (std::size_t k = 0; k < nf; ++k)
    resid[static_cast<Eigen::Index>(k)] *= p.variables[free[k]].upper - p.variables[free[k]].lower;
  s.kkt_residual = resid.norm() / p.objective.scale;
  for (std::size_t c = 0; c < active_con.size(); ++c) {
    auto& con = s.constraints[active_con[c]];
    con.multiplier = lambda[static_cast<Eigen::Index>(c)];
    con.sensitivity = -con.multiplier;
  }
  for (std::size_t b = 0; b < active_bounds.size(); ++b) {
    auto& v = s.variables[free[active_bounds[b].k]];
    v.bound_multiplier = lambda[static_cast<Eigen::Index>(active_con.size() + b)];
    // Raising a lower bound costs +mu, raising an upper bound saves mu.
    v.sensitivity = active_bounds[b].sign < 0 ? v.bound_multiplier : -v.bound_multiplier;
  }
  // Fixed variables: d f*/d x_j = d L/d x_j = df/dx_j + sum lambda_i dg_i/dx_j.
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    if (!p.variables[j].fixed) continue;
    double d = gf[j];
    for (std::size_t c = 0; c < active_con.size(); ++c)
      d += lambda[static_cast<Eigen::Index>(c)] * gg[active_con[c]][j];
    s.variables[j].sensitivity = d;
  }
}

}  // namespace

// In the order of OptimizerTermination (kConverged, kMaxEvaluations, kRoundoffLimited,
// kForcedStop, kInfeasible, kFailure).
constexpr const char* kTerminations[] = {"converged",   "maximum evaluations", "roundoff limited",
                                         "forced stop", "infeasible",          "failure"};

const char* to_string(OptimizerTermination t) {
  return name_of(t, kTerminations, "failure");
}

void OptimizationProblem::validate() const {
  if (variables.empty()) throw InputError("optimizer: the problem has no design variables");
  if (!objective.value) throw InputError("optimizer: the objective has no value function");
  if (!(objective.scale > 0) || !std::isfinite(objective.scale))
    throw InputError("optimizer: objective '" + objective.name + "' scale must be > 0");
  bool any_free = false;
  for (const auto& v : variables) {
    std::ostringstream os;
    if (!std::isfinite(v.lower) || !std::isfinite(v.upper) || !(v.lower < v.upper)) {
      os << "optimizer: variable '" << v.name << "' bounds [" << v.lower << ", " << v.upper << "] "
         << v.unit << " must be finite with lower < upper";
      throw InputError(os.str());
    }
    for (const auto* val : {&v.fixed, &v.start})
      if (*val && !(**val >= v.lower && **val <= v.upper)) {
        os << "optimizer: variable '" << v.name << "' " << (val == &v.fixed ? "fixed" : "start")
           << " value " << **val << " is outside [" << v.lower << ", " << v.upper << "] " << v.unit;
        throw InputError(os.str());
      }
    if (!v.fixed) any_free = true;
  }
  if (!any_free) throw InputError("optimizer: every design variable is fixed");
  if (variables.size() > std::size(kPrimes))
    throw InputError("optimizer: at most " + std::to_string(std::size(kPrimes)) +
                     " design variables (the Halton set's bases)");
  for (const auto& c : constraints) {
    if (!c.value) throw InputError("optimizer: constraint '" + c.name + "' has no value function");
    if (!(c.scale > 0) || !std::isfinite(c.scale))
      throw InputError("optimizer: constraint '" + c.name + "' scale must be > 0");
  }
}

bool OptimizerOptions::IsValid(std::string* why) const {
  if (multistart_points < 1) return invalid(why, "multistart_points must be >= 1");
  if (multistart_local_runs < 1 || multistart_local_runs > multistart_points)
    return invalid(why, "multistart_local_runs must be in [1, multistart_points]");
  if (global_max_evaluations < 10) return invalid(why, "global_max_evaluations must be >= 10");
  if (local_max_evaluations < 10) return invalid(why, "local_max_evaluations must be >= 10");
  if (!(x_tolerance_rel > 0 && x_tolerance_rel < 1))
    return invalid(why, "x_tolerance_rel must be in (0, 1)");
  if (!(f_tolerance_rel > 0 && f_tolerance_rel < 1))
    return invalid(why, "f_tolerance_rel must be in (0, 1)");
  if (!(feasibility_tolerance > 0 && feasibility_tolerance < 1))
    return invalid(why, "feasibility_tolerance must be in (0, 1)");
  if (!(active_tolerance >= feasibility_tolerance && active_tolerance < 1))
    return invalid(why, "active_tolerance must be in [feasibility_tolerance, 1)");
  if (!(finite_difference_step_rel > 0 && finite_difference_step_rel < 0.1))
    return invalid(why, "finite_difference_step_rel must be in (0, 0.1)");
  return true;
}

std::string OptimizerSummary::BriefReport() const {
  std::ostringstream os;
  os << "optimizer: " << to_string(termination) << (feasible ? ", feasible" : ", infeasible")
     << ", objective " << objective << ", max scaled violation " << max_scaled_violation << ", "
     << evaluations << " evaluations, " << local_runs << " local runs";
  if (!violated_constraints.empty()) {
    os << "; cannot hold:";
    for (const auto& n : violated_constraints) os << " " << n;
  }
  return os.str();
}

std::string OptimizerSummary::FullReport() const {
  std::ostringstream os;
  os << BriefReport() << "\n" << message << "\n";
  for (const auto& v : variables)
    os << "  " << v.name << " = " << v.value << " " << v.unit << (v.fixed ? " (fixed)" : "")
       << (v.at_lower ? " (at lower bound)" : "") << (v.at_upper ? " (at upper bound)" : "")
       << (v.fixed || v.at_lower || v.at_upper
               ? ", d f*/d " + std::string(v.fixed ? "value" : "bound") + " = " +
                     std::to_string(v.sensitivity)
               : "")
       << "\n";
  for (const auto& c : constraints)
    os << "  " << c.name << " = " << c.value << " (scaled " << c.scaled_value << ")"
       << (c.active ? ", active, multiplier " + std::to_string(c.multiplier) : "") << "\n";
  os << "  KKT residual " << kkt_residual
     << (finite_difference_gradients ? " (central-difference gradients)" : "") << "\n";
  return os.str();
}

OptimizerSummary minimize(const OptimizationProblem& problem, const OptimizerOptions& options) {
  problem.validate();
  std::string why;
  if (!options.IsValid(&why)) throw InputError("optimizer options: " + why);
  Evaluator ev(problem, options);
  const std::size_t nf = ev.n_free();
  const double tol = options.feasibility_tolerance;

  std::vector<double> x0(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    const auto& v = problem.variables[ev.free_indices()[k]];
    x0[k] = v.start ? *v.start : 0.5 * (v.lower + v.upper);
  }
  ev.evaluate(x0.data());

  // Global stage: candidate starts for the local stage.
  std::vector<std::vector<double>> starts{x0};
  if (options.global == GlobalStage::kMultistartHalton) {
    std::vector<Evaluator::Point> pts;
    for (const auto& x : halton_points(ev, options.multistart_points, options.seed))
      pts.push_back(ev.evaluate(x.data()));
    std::sort(pts.begin(), pts.end(),
              [&](const auto& a, const auto& b) { return better_start(a, b, tol); });
    starts.clear();
    for (int k = 0; k < options.multistart_local_runs; ++k) starts.push_back(pts[k].xf);
  } else if (options.global == GlobalStage::kIsres || options.global == GlobalStage::kMlslLds) {
    nlopt::srand(options.seed);
    std::vector<double> x = x0;
    if (options.global == GlobalStage::kIsres) {
      nlopt::opt opt(nlopt::GN_ISRES, static_cast<unsigned>(nf));
      set_bounds(opt, ev);
      opt.set_maxeval(options.global_max_evaluations);
      run_nlopt(opt, ev, x);
    } else {
      // MLSL handles bounds only: it runs on the augmented Lagrangian's bound-constrained
      // subproblems (NLopt AUGLAG), with COBYLA as MLSL's local search.
      nlopt::opt local(nlopt::LN_COBYLA, static_cast<unsigned>(nf));
      local.set_xtol_rel(1e-6);
      local.set_maxeval(std::max(50, options.local_max_evaluations / 10));
      nlopt::opt mlsl(nlopt::G_MLSL_LDS, static_cast<unsigned>(nf));
      set_bounds(mlsl, ev);
      mlsl.set_local_optimizer(local);
      mlsl.set_maxeval(std::max(100, options.global_max_evaluations / 10));
      nlopt::opt opt(nlopt::AUGLAG, static_cast<unsigned>(nf));
      set_bounds(opt, ev);
      opt.set_local_optimizer(mlsl);
      opt.set_maxeval(options.global_max_evaluations);
      opt.set_xtol_rel(1e-6);
      run_nlopt(opt, ev, x);
    }
    starts = {x};
  }

  // No feasible point yet: minimise the largest scaled violation from the least violating starts.
  if (!ev.has_feasible()) {
    std::vector<std::vector<double>> phase1{ev.least_violating().xf};
    for (const auto& s : starts) phase1.push_back(s);
    for (const auto& s : phase1) {
      minimise_violation(ev, s);
      if (ev.has_feasible()) break;
    }
  }

  OptimizerSummary summary;
  if (ev.has_feasible()) {
    // Local stage: from the best feasible point and the global stage's starts.
    std::vector<std::vector<double>> local_starts{ev.best_feasible().xf};
    for (const auto& s : starts)
      if (std::find(local_starts.begin(), local_starts.end(), s) == local_starts.end())
        local_starts.push_back(s);
    bool converged = false, maxeval = false, roundoff = false, forced = false,
         infeasible_stop = false;
    for (const auto& s : local_starts) {
      nlopt::opt opt(local_algorithm(options.local), static_cast<unsigned>(nf));
      set_bounds(opt, ev);
      opt.set_maxeval(options.local_max_evaluations);
      opt.set_xtol_rel(options.x_tolerance_rel);
      opt.set_ftol_rel(options.f_tolerance_rel);
      std::vector<double> x = s;
      const nlopt::result r = run_nlopt(opt, ev, x);
      ++summary.local_runs;
      summary.last_local_x = ev.full(x.data());
      summary.last_local_feasible = ev.evaluate(x.data()).violation <= tol;
      summary.last_local_result = result_name(r);
      if (r == nlopt::MAXEVAL_REACHED)
        maxeval = true;
      else if (r == nlopt::ROUNDOFF_LIMITED)
        roundoff = true;
      else if (r == nlopt::FORCED_STOP)
        forced = true;
      else if (r > 0 && summary.last_local_feasible)
        converged = true;
      else if (r > 0)
        infeasible_stop = true;  // COBYLA's "success" at an infeasible point
    }
    if (converged)
      summary.termination = OptimizerTermination::kConverged;
    else if (maxeval)
      summary.termination = OptimizerTermination::kMaxEvaluations;
    else if (roundoff)
      summary.termination = OptimizerTermination::kRoundoffLimited;
    else if (forced)
      summary.termination = OptimizerTermination::kForcedStop;
    else
      summary.termination = OptimizerTermination::kFailure;
    if (!converged && infeasible_stop)
      summary.message = "every local run stopped at an infeasible point; ";
  } else {
    summary.termination = OptimizerTermination::kInfeasible;
  }

  // The answer: the best feasible point over every evaluation, evaluated once more (a function
  // that changed between calls would show here), or the least violating point.
  const Evaluator::Point best = ev.has_feasible() ? ev.best_feasible() : ev.least_violating();
  const Evaluator::Point recheck = ev.evaluate(best.xf.data());
  summary.x = ev.full(best.xf.data());
  summary.objective = problem.objective.value(summary.x);
  summary.max_scaled_violation = std::max(0.0, recheck.violation);
  summary.feasible = recheck.violation <= tol;
  if (ev.has_feasible() && !summary.feasible)
    throw InstabilityError(
        "optimizer: the best feasible point is infeasible when evaluated again "
        "(the problem's functions are not deterministic): " +
        ev.describe(summary.x));
  for (std::size_t j = 0; j < problem.variables.size(); ++j) {
    VariableAtOptimum v;
    v.name = problem.variables[j].name;
    v.unit = problem.variables[j].unit;
    v.value = summary.x[j];
    v.fixed = problem.variables[j].fixed.has_value();
    summary.variables.push_back(v);
  }
  for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
    ConstraintAtOptimum c;
    c.name = problem.constraints[i].name;
    c.value = recheck.g[i];
    c.scaled_value = recheck.g[i] / problem.constraints[i].scale;
    summary.constraints.push_back(c);
  }
  if (summary.feasible) {
    kkt_analysis(ev, summary.x, summary);
    std::ostringstream os;
    os << "best feasible point of " << ev.evaluations()
       << " evaluations (last local run: " << summary.last_local_result << ", its own point "
       << (summary.last_local_feasible ? "feasible" : "infeasible") << ")";
    summary.message += os.str();
  } else {
    std::vector<std::pair<double, std::string>> v;
    for (const auto& c : summary.constraints)
      if (c.scaled_value > tol) v.push_back({c.scaled_value, c.name});
    std::sort(v.rbegin(), v.rend());
    for (const auto& [val, name] : v) summary.violated_constraints.push_back(name);
    std::ostringstream os;
    os << "infeasible: the least violating point found (largest scaled violation "
       << summary.max_scaled_violation << " > " << tol << ") still violates";
    for (const auto& [val, name] : v) os << " '" << name << "' (" << val << ")";
    os << " at " << ev.describe(summary.x);
    summary.message = os.str();
  }
  summary.evaluations = ev.evaluations();
  summary.finite_difference_gradients = ev.used_finite_differences();
  return summary;
}

std::vector<ParetoPoint> epsilon_constraint_front(const OptimizationProblem& problem,
                                                  const NamedFunction& objective_b,
                                                  const std::vector<double>& epsilons,
                                                  const OptimizerOptions& options) {
  if (!objective_b.value) throw InputError("epsilon_constraint_front: objective_b has no value");
  if (epsilons.empty()) throw InputError("epsilon_constraint_front: no epsilon values");
  std::vector<ParetoPoint> front;
  OptimizationProblem p = problem;
  std::optional<std::vector<double>> warm;
  for (double eps : epsilons) {
    if (!std::isfinite(eps)) throw InputError("epsilon_constraint_front: epsilon must be finite");
    OptimizationProblem q = p;
    NamedFunction c;
    c.name = objective_b.name + " <= epsilon";
    c.unit = objective_b.unit;
    c.scale = objective_b.scale;
    c.value = [f = objective_b.value, eps](const std::vector<double>& x) { return f(x) - eps; };
    if (objective_b.gradient) c.gradient = objective_b.gradient;
    q.constraints.push_back(c);
    if (warm)
      for (std::size_t j = 0; j < q.variables.size(); ++j)
        if (!q.variables[j].fixed) q.variables[j].start = (*warm)[j];
    ParetoPoint pt;
    pt.epsilon = eps;
    pt.summary = minimize(q, options);
    pt.objective_a = pt.summary.objective;
    pt.objective_b = objective_b.value(pt.summary.x);
    if (pt.summary.feasible) warm = pt.summary.x;
    front.push_back(std::move(pt));
  }
  return front;
}

}  // namespace beltlab::designer
