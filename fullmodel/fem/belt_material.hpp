#pragma once
// The belt as an orthotropic ABD shell (no membrane-bending coupling, B = 0): the carcass carries
// longitudinal tension (membrane stiffness A from Ex, Ey, Gxy, vxy and thickness), rubber and
// lateral plies carry bending (D given directly or integrated over layers). Axis x runs along the
// belt, y across it. The transverse bending stiffness may drop in edge zones (pipe belts, seed 000
// section 2.1). Viscoelasticity: Kelvin-Voigt, stress = C (eps + tau_KV d eps/dt).
#include <Eigen/Core>
#include <vector>

namespace beltlab::fem {

/// One ply of a layered belt, from the bottom cover up.
struct BeltLayer {
  double thickness_m = 0;
  double Ex_Pa = 0, Ey_Pa = 0, Gxy_Pa = 0, vxy = 0;
};

struct BeltMaterial {
  // Membrane (smeared over the whole thickness).
  double Ex_Pa = 0, Ey_Pa = 0, Gxy_Pa = 0, vxy = 0;
  double thickness_m = 0;
  double density_kg_m3 = 0;
  // Bending stiffness per width: Mx = Dx kx + D1 ky, My = D1 kx + Dy ky, Mxy = Dxy (2 kxy);
  // D1 = vxy Dy (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, sec. 85).
  double Dx_Nm = 0, Dy_Nm = 0, Dxy_Nm = 0;
  // Edge zones: Dy (and D1 by sqrt) multiplied by edge_factor within edge_width of either edge.
  double edge_width_m = 0, edge_factor = 1;
  // Kelvin-Voigt retardation time (stiffness-proportional damping) and mass-proportional factor.
  double kelvin_voigt_time_s = 0;
  double mass_damping_1_s = 0;

  /// Throws InputError naming `prefix`.field and its allowed range for a bad value.
  void validate(const std::string& prefix) const;
  /// Sets Dx, Dy, Dxy by integrating the plies' plane-stress stiffness about the mid-plane
  /// (classical laminate theory, D_ij = sum Q_ij (z_k+1^3 - z_k^3)/3); thickness must match.
  void set_bending_from_layers(const std::vector<BeltLayer>& layers, const std::string& prefix);

  double mass_per_area() const { return density_kg_m3 * thickness_m; }
  /// Membrane stiffness A (N/m), Voigt (eps_x, eps_y, gamma_xy).
  Eigen::Matrix3d membrane() const;
  /// Bending stiffness D (N m) at distance s from the belt's y = 0 edge of a belt of width w.
  Eigen::Matrix3d bending(double s, double width) const;
};

}  // namespace beltlab::fem
