#pragma once
// A static load ramp finished by continuation in the belt's bending stiffness, for the ramps
// that load stepping (BeltProblem::solve_static) cannot finish: the rest of the ramp is solved
// with the bending law scaled down, then the scale is raised back to 1 at the full load in
// geometric steps, each a Newton solve from the equilibrium of the step before (natural
// parameter continuation: Allgower & Georg, Introduction to Numerical Continuation Methods,
// SIAM 2003, ch. 1). The answer is an equilibrium of the unscaled belt to the Newton tolerance.
//
// Why: the trough's belt starts pressed into the troughing shape from its flat stress-free
// state (seed 001 fig. 2 a). With a transversely stiff belt (Dy of 5 N m and more) the first
// Newton steps release the bending at once and fling the belt up off the centre roll; from
// there it lies on a few quadrature points at its edges over the wing rolls, and Newton crawls
// back (a line-search step of 1/32 per iteration) until the iteration limit, at every load
// factor, since the released bending and not the belt weight drives it. Less stiff, the belt
// stays on the rolls; from that equilibrium each raise of the stiffness is a small change.
#include <string>

#include "belt_problem.hpp"

namespace beltlab::fem {

struct BendingContinuation {
  double first_scale = 0.25;    // of the bending law, for the rest of the ramp
  double min_scale = 1.0 / 64;  // a first scale below which the ramp is given up
  int steps = 8;                // geometric steps from the first scale back to 1
  int max_halvings = 4;         // of failing steps (in the log of the scale), in all
};

/// Finishes `ramp` (from its load factor to 1) on `problem`, whose model is `model`, by
/// continuation in the bending stiffness (header comment): the rest of the ramp with the
/// bending law times first_scale (a quarter of it again where that ramp fails, down to
/// min_scale), then the scale raised to 1 at load factor 1. Contributions are committed after
/// each converged solve; x and ramp end converged at load factor 1 with the model's own
/// bending law. Throws NewtonFailure when the ramp fails at min_scale too or the raising steps
/// have failed more than max_halvings times (the model's bending law is restored, x holds the
/// continuation's last converged state). Returns the Newton iterations.
int finish_ramp_by_bending_continuation(BeltProblem& problem, BeltModel& model,
                                        NewtonSolver& newton, Eigen::VectorXd& x, LoadRamp& ramp,
                                        const std::string& label,
                                        const BendingContinuation& options = {});

}  // namespace beltlab::fem
