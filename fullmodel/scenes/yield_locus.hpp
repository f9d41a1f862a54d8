#pragma once
// The evaluation of a shear test after Jenike and Schulze (D. Schulze, Powders and Bulk Solids,
// Springer 2008, ch. 3; ASTM D6773, ring shear tester): the bulk is pre-sheared at a normal stress
// sigma_pre to steady flow (shear stress tau_pre), then sheared to failure at lower normal
// stresses sigma_i (shear stresses tau_i, the yield locus).
//  - The linearised yield locus is the straight line tau = c + tan(phi_lin) sigma fitted to the
//    points (sigma_i, tau_i), weighted by their errors; phi_lin is the linearised angle of
//    internal friction, c its intercept (the cohesion of the linearised locus).
//  - The Mohr circle of steady flow passes through the pre-shear point and touches the
//    linearised yield locus at or before it (the locus ends at the pre-shear point); its centre s
//    and radius R give the major principal stress of steady flow, sigma_1 = s + R, and the
//    effective angle of internal friction, sin(phi_e) = R / s (the slope of the effective yield
//    locus, the line through the origin that touches the circle).
//  - The unconfined yield strength is the diameter of the Mohr circle through the origin that
//    touches the linearised yield locus, sigma_c = 2 c cos(phi_lin) / (1 - sin(phi_lin)).
// For a cohesionless bulk (c = 0) whose pre-shear point lies on the locus, phi_e = phi_lin.
#include <vector>

namespace beltlab::fullmodel {

struct StressPoint {
  double normal_stress_Pa = 0, normal_stress_std_error_Pa = 0;
  double shear_stress_Pa = 0, shear_stress_std_error_Pa = 0;
};

struct YieldLocusEvaluation {
  double linearized_angle_deg = 0, linearized_angle_std_error_deg = 0;
  double intercept_Pa = 0, intercept_std_error_Pa = 0;
  double effective_angle_deg = 0, effective_angle_std_error_deg = 0;
  double major_principal_stress_Pa = 0, major_principal_stress_std_error_Pa = 0;
  double unconfined_yield_strength_Pa = 0, unconfined_yield_strength_std_error_Pa = 0;
  /// Weighted residual sum of squares of the line over its degrees of freedom (points - 2); 0
  /// for two points. Above 1 the points scatter about the line more than their errors say (a
  /// curved locus, or errors that are too small), and every standard error is widened by its
  /// square root (Birge ratio).
  double reduced_chi2 = 0;
  /// The pre-shear point lies above the linearised yield locus (no Mohr circle through it can
  /// touch the locus): the circle is then taken through the point of the locus below it, and
  /// this is how far above it lies, Pa (0 otherwise).
  double preshear_above_locus_Pa = 0;
};

/// Evaluates a shear test: at least two yield locus points at distinct normal stresses, every
/// stress positive; standard errors by first-order propagation of the given ones (central
/// differences; the points independent). Throws std::invalid_argument for fewer than two points
/// or non-positive stresses, std::domain_error where no Mohr circle of steady flow exists (a
/// locus that does not rise with the normal stress).
YieldLocusEvaluation evaluate_yield_locus(const StressPoint& preshear,
                                          const std::vector<StressPoint>& yield_points);

}  // namespace beltlab::fullmodel
