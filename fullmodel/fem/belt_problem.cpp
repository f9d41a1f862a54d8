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
  s.pattern = model_.pattern().zero_matrix();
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

int BeltProblem::solve_static(NewtonSolver& newton, Eigen::VectorXd& x, int steps,
                              const std::string& label, double lambda0,
                              const std::function<void(double)>& on_step) {
  int iterations = 0;
  double lambda = lambda0, dl = (1.0 - lambda0) / std::max(steps, 1);
  const double dl_min = dl / 64;
  bool recovered = false;  // a failed increment was halved and the ramp went on
  while (lambda < 1.0 - 1e-12) {
    const double target = std::min(1.0, lambda + dl);
    Eigen::VectorXd trial = x;
    try {
      const auto rep = newton.solve(static_system(target), trial,
                                    label + " (load factor " + std::to_string(target) + ")");
      iterations += rep.iterations;
    } catch (const NewtonFailure&) {
      if (dl * 0.5 < dl_min) throw;
      dl *= 0.5;
      recovered = true;
      continue;
    }
    x = trial;
    lambda = target;
    commit(x);
    if (on_step) on_step(lambda);
  }
  // The failed attempt saved its state for a diagnosis that is no longer the run's: left there,
  // the file would look like the record of a failure (NewtonOptions::failure_state_path).
  if (recovered && !newton.options().failure_state_path.empty())
    std::remove(newton.options().failure_state_path.c_str());
  return iterations;
}

}  // namespace beltlab::fem
