#pragma once
// Damping ratio that reproduces a given coefficient of restitution exactly.
//
// The LIGGGHTS viscoelastic law takes beta = ln(e)/sqrt(ln(e)^2 + pi^2), which is exact for a
// linear spring-dashpot whose force may turn attractive, and (Antypov & Elliott, EPL 94, 2011)
// equally exact for the unclipped Hertz law with the damping coefficient 2 sqrt(5/6) beta
// sqrt(Sn m*), Sn ~ delta^1/2 (tests/dem/test_restitution.cpp checks both). Once the normal force
// is clipped at zero, the rebound restitution differs from e (hertz: e = 0.2 gives 0.325;
// Schwager & Poeschel, PRE 75, 2007; Thornton, Cummins & Cleary, Powder Technol. 233, 2013). The
// rebound restitution depends on beta alone, not on the impact speed or the stiffness, because the
// contact ODE has a dimensionless form:
//   hertz: x'' = -x^(3/2) - sqrt(5) b x^(1/4) x'      (b = |beta|; x = delta/delta0, x'(0) = 1)
//   hooke: x'' = -x - 2 b x'
// with the force clipped at zero. We integrate it (RK4) and invert e(b) by bisection.
namespace beltlab::dem {

enum class NormalModel;

/// Rebound restitution of the dimensionless clipped contact ODE for damping ratio b >= 0.
double restitution_of_damping(NormalModel model, double b);
/// The damping ratio b giving rebound restitution e, 0 < e <= 1, to 1e-6 in e.
double damping_for_restitution(NormalModel model, double e);

}  // namespace beltlab::dem
