#include "belt_problem.hpp"

#include <cmath>
#include <cstdio>

namespace beltlab::fem {

BeltProblem::BeltProblem(const BeltModel& model)
    : fixed(model.dofs(), 0),
      dead_load(Eigen::VectorXd::Zero(model.dofs())),
      base_load(Eigen::VectorXd::Zero(model.dofs())),
      model_(model) {}

NewtonSystem BeltProblem::static_system(double lambda) const {
  NewtonSystem s;
  s.pattern = &model_.pattern().zero_pattern();
  s.fixed = fixed;
  s.evaluate = [this, lambda](const Eigen::VectorXd& x, Eigen::VectorXd& r, SparseMatrix* K,
                              bool& symmetric, double& scale) {
    Eigen::VectorXd f;
    model_.internal_forces(x, nullptr, f, K);
    double cscale = 0;
    for (const auto* c : contributions) {
      c->add(x, f, K, symmetric);
      cscale = std::max(cscale, c->force_scale());
    }
    r = base_load + lambda * dead_load - f;
    // Scale: the larger of the applied load and the internal forces (pretension, contact).
    scale = std::max({(base_load + lambda * dead_load).norm(), f.norm() * 1e-2, cscale});
  };
  return s;
}

Eigen::VectorXd BeltProblem::resisting_forces(const Eigen::VectorXd& x) const {
  Eigen::VectorXd f;
  model_.internal_forces(x, nullptr, f, nullptr);
  bool sym = true;
  for (const auto* c : contributions) c->add(x, f, nullptr, sym);
  return f;
}

void BeltProblem::commit(const Eigen::VectorXd& x) {
  for (auto* c : contributions) c->commit(x);
}

void BeltProblem::begin_step(double dt, double evaluation_fraction) {
  for (auto* c : contributions) c->begin_step(dt, evaluation_fraction);
}

LoadRamp LoadRamp::start(double lambda0, int steps) {
  LoadRamp r;
  r.load_factor = lambda0;
  r.increment = (1.0 - lambda0) / std::max(steps, 1);
  r.min_increment = r.increment / 64;
  return r;
}

int BeltProblem::solve_static(NewtonSolver& newton, Eigen::VectorXd& x, int steps,
                              const std::string& label, double lambda0,
                              const std::function<void(double)>& on_step) {
  LoadRamp ramp = LoadRamp::start(lambda0, steps);
  return solve_static(newton, x, ramp, label, [&on_step](const LoadRamp& r) {
    if (on_step) on_step(r.load_factor);
  });
}

int BeltProblem::solve_static(NewtonSolver& newton, Eigen::VectorXd& x, LoadRamp& ramp,
                              const std::string& label,
                              const std::function<void(const LoadRamp&)>& after_increment) {
  int iterations = 0;
  while (!ramp.done()) {
    const double target = std::min(1.0, ramp.load_factor + ramp.increment);
    Eigen::VectorXd trial = x;
    try {
      const auto rep = newton.solve(static_system(target), trial,
                                    label + " (load factor " + std::to_string(target) + ")");
      iterations += rep.iterations;
    } catch (const NewtonFailure&) {
      if (ramp.increment * 0.5 < ramp.min_increment) throw;
      ramp.increment *= 0.5;
      ramp.recovered = true;
      continue;
    }
    x = trial;
    ramp.load_factor = target;
    commit(x);
    if (after_increment) after_increment(ramp);
  }
  // The failed attempt saved its state for a diagnosis that is no longer the run's: left there,
  // the file would look like the record of a failure (NewtonOptions::failure_state_path).
  if (ramp.recovered && !newton.options().failure_state_path.empty())
    std::remove(newton.options().failure_state_path.c_str());
  return iterations;
}

}  // namespace beltlab::fem
