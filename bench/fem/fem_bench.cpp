// FEM benchmarks, driven by the scripts in bench/fem/:
//   fem_bench trough   the trough_empty static Newton step against a bare CHOLMOD solve
//                      (bench/fem/trough_newton.sh; element size BENCH_ELEMENT)
//   fem_bench strip    a simply supported isotropic strip under pressure, its deflections for
//                      the CalculiX comparison (bench/fem/calculix_span.py; CCX_* variables)
//   fem_bench residual the belt's internal forces without the tangent, as the coupled trough's
//                      modified Newton evaluates most (viscous, moving, with the rate forces):
//                      time per evaluation and per quadrature point at the OpenMP thread count
//                      (BENCH_ELEMENT, BENCH_EVALUATIONS)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fullmodel/fem/belt_problem.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "tests/fem/fem_test_support.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double env(const char* name, double dflt) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : dflt;
}

/// The trough_empty static Newton step against a bare CHOLMOD solve of its final tangent.
void trough_newton() {
  // The trough_empty model (data/scenes/trough_empty.toml values), frictionless so that every
  // tangent is symmetric and the comparison is CHOLMOD against CHOLMOD.
  const double h = env("BENCH_ELEMENT", 0.02);
  BeltMaterial mat = test::material(5.0, 3.0, 1.0, 0.3, 6.3e8, 0.01, 1150);
  mat.Ey_Pa = 2e8;
  mat.Gxy_Pa = 3e7;
  TroughedStation st;
  StripSpec spec = test::strip(2.0, 0.8, static_cast<int>(std::lround(2.0 / h)),
                               static_cast<int>(std::lround(0.8 / h)) | 1);
  BeltModel model(BeltMesh(spec), mat);
  std::vector<IdlerRoll> rolls;
  for (int k = 0; k < 3; ++k)
    for (auto& r : st.rolls(k, k * 1.0)) rolls.push_back(r);
  RollContact contact(model, rolls, ContactParameters{1e9, 1e8, 0.0});
  BeltProblem prob(model);
  prob.contributions.push_back(&contact);
  const auto& mesh = model.mesh();
  for (int j = 0; j < mesh.ny(); ++j) prob.fix(mesh.cp(0, j), 0);
  prob.fix(mesh.cp(0, mesh.ny() / 2), 1);
  prob.base_load = model.end_line_load(1, Vec3(100.0 / 0.8, 0, 0));
  prob.dead_load = model.gravity_load(Vec3(0, 0, -9.81));
  Eigen::VectorXd x = mesh.shaped(st.cross_section(0.8, mat.thickness_m));
  const double hx = 2.0 / spec.elements_x, dx = 0.1127 * hx;
  for (int i = 0; i < mesh.control_points(); ++i) x[3 * i + 2] -= dx * dx / 0.054;
  NewtonSolver newton;
  const auto t0 = std::chrono::steady_clock::now();
  const auto rep = newton.solve(prob.static_system(1.0), x, "bench");
  const double total = since(t0);
  const auto& lt = newton.linear_solver().timings();
  // The final tangent, solved bare: CHOLMOD analyse + factorise + solve, then factorise + solve.
  const auto sys = prob.static_system(1.0);
  SparseMatrix K = *sys.pattern;
  Eigen::VectorXd r;
  bool sym = true;
  double scale = 0;
  auto ta = std::chrono::steady_clock::now();
  sys.evaluate(x, r, &K, sym, scale);
  const double assemble_one = since(ta);
  BlockPattern::fix_dofs(K, sys.fixed);
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
  auto tb = std::chrono::steady_clock::now();
  llt.analyzePattern(K);
  const double bare_analyse = since(tb);
  tb = std::chrono::steady_clock::now();
  const int reps = 5;
  Eigen::VectorXd y;
  for (int k = 0; k < reps; ++k) {
    llt.factorize(K);
    y = llt.solve(r);
  }
  const double bare = since(tb) / reps;
  const int it = std::max(rep.iterations, 1);
  std::printf(
      "trough_empty Newton benchmark: %d dofs, %ld nonzeros, %d iterations, %lld CHOLMOD / %lld "
      "UMFPACK factorisations\n",
      model.dofs(), static_cast<long>(K.nonZeros()), rep.iterations, lt.cholmod_factorisations,
      lt.umfpack_factorisations);
  std::printf(
      "  per Newton iteration: total %.4f s = assembly (incl. line search) %.4f s + linear solve "
      "%.4f s (factorise %.4f s)\n",
      total / it, rep.assemble_s / it, rep.solve_s / it, lt.factorise_s / it);
  std::printf("  one assembly (residual + tangent): %.4f s\n", assemble_one);
  std::printf("  bare CHOLMOD on the same matrix: factorise + solve %.4f s (analyse once %.4f s)\n",
              bare, bare_analyse);
  std::printf("  ratio Newton iteration / bare solve: %.2f\n", (total / it) / bare);
}

/// A simply supported isotropic strip under pressure: its deflection at mid-span.
void supported_strip() {
  // Strip l x b, ends simply supported (w = 0 along x = 0 and x = l), long edges free, uniform
  // pressure p, isotropic E, nu, thickness t: D = E t^3/(12 (1 - nu^2)).
  const double l = env("CCX_L", 1.0), b = env("CCX_B", 0.8), t = env("CCX_T", 0.01);
  const double E = env("CCX_E", 2e8), nu = env("CCX_NU", 0.3), p = env("CCX_P", 100.0);
  const int ne = static_cast<int>(env("CCX_NE", 32));
  const double D = E * t * t * t / (12 * (1 - nu * nu));
  BeltMaterial m;
  m.Ex_Pa = m.Ey_Pa = E;
  m.Gxy_Pa = E / (2 * (1 + nu));
  m.vxy = nu;
  m.thickness_m = t;
  m.density_kg_m3 = 1000;
  m.Dx_Nm = m.Dy_Nm = D;
  m.Dxy_Nm = 0.5 * (1 - nu) * D;
  BeltModel model(BeltMesh(test::strip(l, b, ne, static_cast<int>(ne * b / l) | 1)), m);
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  for (int j = 0; j < mesh.ny(); ++j) {
    prob.fix(mesh.cp(0, j), 2);
    prob.fix(mesh.cp(mesh.nx() - 1, j), 2);
    prob.fix(mesh.cp(0, j), 0);
  }
  prob.fix(mesh.cp(0, mesh.ny() / 2), 1);
  prob.dead_load = model.pressure_load(-p);
  Eigen::VectorXd x = mesh.reference();
  NewtonSolver newton;
  prob.solve_static(newton, x, 1, "ccx strip");
  for (double eta : {0.5 * b, 0.0})
    std::printf("beltlab_deflection eta=%.4f w=%.9e\n", eta,
                -(mesh.point(x, mesh.sample(0.5 * l, eta)) -
                  mesh.point(mesh.reference(), mesh.sample(0.5 * l, eta)))
                     .z());
}

/// The belt's residual alone: the trough's belt (a periodic 2 m strip, 1.4 m wide, troughed
/// shape, Kelvin-Voigt, moving at 4 m/s), a slightly perturbed state and velocity.
void belt_residual() {
  const double h = env("BENCH_ELEMENT", 0.05);
  const int evaluations = static_cast<int>(env("BENCH_EVALUATIONS", 2000));
  BeltMaterial mat = test::material(5.0, 3.0, 1.0, 0.3, 6.3e8, 0.01, 1150);
  mat.kelvin_voigt_time_s = 2e-3;
  StripSpec spec = test::strip(2.0, 1.4, static_cast<int>(std::lround(2.0 / h)),
                               static_cast<int>(std::lround(1.4 / h)));
  spec.periodic_x = true;
  BeltModel model(BeltMesh(spec), mat, 4.0);
  TroughedStation st;
  Eigen::VectorXd x = model.mesh().shaped(st.cross_section(1.4, mat.thickness_m));
  Eigen::VectorXd v = Eigen::VectorXd::Zero(x.size());
  for (int k = 0; k < x.size(); ++k) {
    x[k] += 1e-4 * std::sin(0.7 * k);
    v[k] = 1e-2 * std::cos(1.3 * k);
  }
  Eigen::VectorXd f, f_rate;
  double energy = model.internal_forces(x, &v, f, nullptr, 1.0, 0.0, &f_rate);  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < evaluations; ++k)
    energy += model.internal_forces(x, &v, f, nullptr, 1.0, 0.0, &f_rate);
  const double per = since(t0) / evaluations;
  const long points = static_cast<long>(model.mesh().elements()) * (model.mesh().degree() + 1) *
                      (model.mesh().degree() + 1);
  std::printf("belt residual benchmark: %d dofs, %d elements, %ld quadrature points, %d threads\n",
              model.dofs(), model.mesh().elements(), points, omp_get_max_threads());
  std::printf("  per evaluation %.1f us, per quadrature point %.1f ns (check %.6e)\n", per * 1e6,
              per / points * 1e9, energy + f.norm() + f_rate.norm());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "residual") == 0) {
    belt_residual();
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "trough") == 0) {
    trough_newton();
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "strip") == 0) {
    supported_strip();
    return 0;
  }
  std::fprintf(stderr, "usage: fem_bench trough | strip | residual\n");
  return 2;
}
