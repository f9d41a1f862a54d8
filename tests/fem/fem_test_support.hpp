#pragma once
// Shared set-up of the FEM tests: simple materials and strips.
#include "fullmodel/fem/belt_material.hpp"
#include "fullmodel/fem/belt_mesh.hpp"
#include "fullmodel/fem/belt_problem.hpp"

namespace beltlab::fem::test {

/// An orthotropic material with given bending stiffness and a stiff, thin membrane.
inline BeltMaterial material(double Dx, double Dy, double Dxy, double vxy = 0.0, double E = 1e9,
                             double t = 0.01, double rho = 1000.0) {
  BeltMaterial m;
  m.Ex_Pa = E;
  m.Ey_Pa = 0.5 * E;
  m.Gxy_Pa = 0.3 * E;
  m.vxy = vxy;
  m.thickness_m = t;
  m.density_kg_m3 = rho;
  m.Dx_Nm = Dx;
  m.Dy_Nm = Dy;
  m.Dxy_Nm = Dxy;
  return m;
}

inline StripSpec strip(double length, double width, int ex, int ey, int degree = 2) {
  StripSpec s;
  s.length_m = length;
  s.width_m = width;
  s.elements_x = ex;
  s.elements_y = ey;
  s.degree = degree;
  return s;
}

/// Simply supported ends of a strip: z held along both ends, x along the start, y at one
/// corner (the rigid-body modes), the end free to move in x under an end load.
inline void simply_support(BeltProblem& prob) {
  const auto& mesh = prob.model().mesh();
  for (int j = 0; j < mesh.ny(); ++j) {
    prob.fix(mesh.cp(0, j), 0);
    prob.fix(mesh.cp(0, j), 2);
    prob.fix(mesh.cp(mesh.nx() - 1, j), 2);
  }
  prob.fix(mesh.cp(0, 0), 1);
}

/// A flat strip periodic in x pretensioned by the force T through the seam, solved in the plane:
/// x and y of one centre-line control point and z of all are held (the rigid modes of an
/// in-plane problem; out of plane, the translation in z and the roll about x would be free).
/// Returns the solved configuration; the z restraints stay set.
inline Eigen::VectorXd pretension_periodic_in_plane(BeltProblem& prob, double T,
                                                    NewtonSolver& newton) {
  const auto& mesh = prob.model().mesh();
  prob.fix(mesh.cp(0, mesh.ny() / 2), 0);
  prob.fix(mesh.cp(0, mesh.ny() / 2), 1);
  for (int c = 0; c < mesh.control_points(); ++c) prob.fix(c, 2);
  prob.dead_load = prob.model().period_load(T);
  Eigen::VectorXd x = mesh.reference();
  prob.solve_static(newton, x, 1, "pretension");
  return x;
}

}  // namespace beltlab::fem::test
