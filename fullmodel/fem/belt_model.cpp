#include "belt_model.hpp"

#include <stdexcept>
#include <string>

namespace beltlab::fem {

Eigen::MatrixXd kinematic_map(const ShellQuadraturePoint& q) {
  const int n = static_cast<int>(q.shape[0].size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(15, 3 * n);
  for (int k = 0; k < 5; ++k)
    for (int a = 0; a < n; ++a)
      for (int r = 0; r < 3; ++r) G(3 * k + r, 3 * a + r) = q.shape[k + 1][a];
  return G;
}

BeltModel::BeltModel(BeltMesh mesh, BeltMaterial material, double speed,
                     const std::vector<std::pair<int, int>>& coupled_cps)
    : mesh_(std::move(mesh)), material_(std::move(material)), speed_(speed) {
  ppe_ = (mesh_.degree() + 1) * (mesh_.degree() + 1);
  qp_ = mesh_.quadrature(material_, speed_);
  // The element loops (here and in the contacts) take element e's points at e ppe + k.
  for (size_t i = 0; i < qp_.size(); ++i)
    if (qp_[i].element != static_cast<int>(i) / ppe_)
      throw std::logic_error("BeltModel: quadrature point " + std::to_string(i) +
                             " is not in element order");
  // Every element of a tensor-product B-spline patch has (p+1)^2 control points, as many as
  // its (p+1)^2 Gauss points: the shape table and the element kernels rely on it.
  if (ppe_ > kMaxElementPoints)
    throw std::logic_error("BeltModel: degree " + std::to_string(mesh_.degree()) + " gives " +
                           std::to_string(ppe_) + " control points per element, at most " +
                           std::to_string(kMaxElementPoints) + " (degree 4) are supported");
  shape_table_.assign(qp_.size() * 6 * ppe_, 0.0);
  for (size_t i = 0; i < qp_.size(); ++i) {
    for (int d = 0; d < 6; ++d) {
      if (static_cast<int>(qp_[i].shape[d].size()) != ppe_)
        throw std::logic_error("BeltModel: quadrature point " + std::to_string(i) + " has " +
                               std::to_string(qp_[i].shape[d].size()) +
                               " shape functions, expected " + std::to_string(ppe_));
      std::copy(qp_[i].shape[d].begin(), qp_[i].shape[d].end(),
                shape_table_.begin() + (i * 6 + d) * ppe_);
    }
  }
  std::vector<std::vector<int>> cps(mesh_.elements());
  std::vector<std::vector<double>> shifts(mesh_.elements());
  for (int e = 0; e < mesh_.elements(); ++e) {
    cps[e] = mesh_.element_control_points(e);
    shifts[e] = mesh_.element_period_shifts(e);
  }
  // Periodic: the mass matrix gets a P row too, the kinetic energy of the wrapped points'
  // x velocity v_cp + s dP/dt (consistent with the position map; see docs/fem.md).
  pattern_ = mesh_.periodic_x()
                 ? std::make_unique<BlockPattern>(mesh_.dofs(), cps, std::move(shifts),
                                                  mesh_.period_dof(), coupled_cps)
                 : std::make_unique<BlockPattern>(
                       mesh_.dofs(), cps, std::vector<std::vector<double>>{}, -1, coupled_cps);
  colouring_ = std::make_unique<ElementColouring>(cps);
  mass_ = pattern_->zero_matrix();
  const double rho_h = material_.mass_per_area();
  for (int e = 0; e < mesh_.elements(); ++e) {
    const int n = static_cast<int>(cps[e].size());
    Eigen::MatrixXd Me = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    for (int k = 0; k < ppe_; ++k) {
      const auto& q = qp_[e * ppe_ + k];
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const double m = rho_h * q.area * q.shape[0][a] * q.shape[0][b];
          for (int r = 0; r < 3; ++r) Me(3 * a + r, 3 * b + r) += m;
        }
    }
    pattern_->add(mass_, e, Me);
  }
}

void BeltModel::set_bending_scale(double factor) {
  if (!(factor > 0))
    throw std::invalid_argument("BeltModel::set_bending_scale: factor " + std::to_string(factor) +
                                ", allowed > 0");
  if (own_bending_.empty()) {
    if (factor == 1.0) return;
    for (const auto& q : qp_) own_bending_.push_back(q.reference.Db);
  }
  for (size_t k = 0; k < qp_.size(); ++k)
    qp_[k].reference.Db =
        factor == 1.0 ? own_bending_[k] : Eigen::Matrix3d(factor * own_bending_[k]);
  bending_scale_ = factor;
}

double BeltModel::total_mass() const {
  double A = 0;
  for (const auto& q : qp_) A += q.area;
  return A * material_.mass_per_area();
}

Eigen::VectorXd BeltModel::gather(const Eigen::VectorXd& x, int e) const {
  const auto& c = mesh_.element_control_points(e);
  Eigen::VectorXd xl(3 * c.size());
  for (size_t a = 0; a < c.size(); ++a)
    xl.segment<3>(3 * a) = mesh_.element_point(x, e, static_cast<int>(a));
  return xl;
}

namespace {
constexpr int kMaxElementPoints = BeltModel::kMaxElementPoints;
template <int NCP>
using ElementPoints = Eigen::Matrix<double, 3, NCP, Eigen::ColMajor, 3,
                                    NCP == Eigen::Dynamic ? kMaxElementPoints : NCP>;
template <int NCP>
using PointShapes =
    Eigen::Map<const Eigen::Matrix<double, NCP, 6, Eigen::ColMajor,
                                   NCP == Eigen::Dynamic ? kMaxElementPoints : NCP, 6>>;
using PointCoordinates = Eigen::Matrix<double, 3, 5>;  // a1, a2, a1,1, a2,2, a1,2 as columns
}  // namespace

double BeltModel::internal_forces(const Eigen::VectorXd& x, const Eigen::VectorXd* v,
                                  Eigen::VectorXd& f, SparseMatrix* K, double cK, double cC,
                                  Eigen::VectorXd* f_rate) const {
  // The quadratic element (the default mesh.degree) gets a kernel of fixed sizes: 2.5 times
  // faster residuals on the trough (bench/RESULTS.md "trough: the belt's element kernel").
  if (ppe_ == 9) return internal_forces_impl<9>(x, v, f, K, cK, cC, f_rate);
  return internal_forces_impl<Eigen::Dynamic>(x, v, f, K, cK, cC, f_rate);
}

template <int NCP>
double BeltModel::internal_forces_impl(const Eigen::VectorXd& x, const Eigen::VectorXd* v,
                                       Eigen::VectorXd& f, SparseMatrix* K, double cK, double cC,
                                       Eigen::VectorXd* f_rate) const {
  f.setZero(dofs());
  if (f_rate) f_rate->setZero(dofs());
  const double tau = material_.kelvin_voigt_time_s;
  const bool viscous = v && tau > 0;
  // The Coriolis force of the Eulerian view, 2 rho h v dx'/dX per area (docs/fem.md), acts on
  // the velocity like a damping term but is skew: it moves energy between modes, dissipates none.
  const bool gyroscopic = v && speed_ != 0;
  // Per element, summed in element order after the coloured loop (element_colouring.hpp).
  const int ne = mesh_.elements();
  const int n = ppe_;
  std::vector<double> energy(ne, 0.0), period_force(ne, 0.0), period_period(ne, 0.0);
  std::vector<double> period_force_rate(f_rate ? ne : 0, 0.0);
  // One element's forces (fe, fe_rate: 3 x n) and, with K, its tangent block into K.
  // fe_rate_out may be null when f_rate is not asked for.
  const auto element = [&](int e, double* fe_out, double* fe_rate_out) {
    double unused_rate[3 * kMaxElementPoints];
    Eigen::Map<ElementPoints<NCP>> fe(fe_out, 3, n),
        fe_rate(fe_rate_out ? fe_rate_out : unused_rate, 3, n);
    ElementPoints<NCP> X(3, n), V(3, n);
    for (int a = 0; a < n; ++a) X.col(a) = mesh_.element_point(x, e, a);
    if (viscous || gyroscopic)  // periodic: v[P] = dP/dt moves the wrapped points
      for (int a = 0; a < n; ++a) V.col(a) = mesh_.element_point(*v, e, a);
    fe.setZero();
    fe_rate.setZero();
    Eigen::MatrixXd Ke;
    if (K) Ke = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    Eigen::Matrix<double, 15, Eigen::Dynamic> T;
    Eigen::Matrix<double, 3, Eigen::Dynamic> row;
    if (K) T.resize(15, 3 * n), row.resize(3, 3 * n);
    for (int k = 0; k < ppe_; ++k) {
      const auto& qp = qp_[e * ppe_ + k];
      const PointShapes<NCP> B(point_shapes(e * ppe_ + k), n, 6);
      // q = G x_e and f_e = G^T g, K_e = G^T H G, with G = [dN_k[a] I3] applied block-wise
      // (G is 5/6 zeros): as matrices, q = X B' and f_e = g B'^T, B' the derivative columns.
      Vec15 q;
      Eigen::Map<PointCoordinates>(q.data()).noalias() = X.lazyProduct(B.template rightCols<5>());
      Vec15 q_rate;
      if (viscous)
        Eigen::Map<PointCoordinates>(q_rate.data()).noalias() =
            V.lazyProduct(B.template rightCols<5>());
      const ShellPointState s =
          evaluate_shell_point(q, qp.reference, K != nullptr, viscous ? &q_rate : nullptr);
      energy[e] += s.energy * qp.area;
      Vec15 g = s.gradient;
      if (viscous) g += tau * s.material_rate;
      fe.noalias() += qp.area * Eigen::Map<const PointCoordinates>(g.data()).lazyProduct(
                                    B.template rightCols<5>().transpose());
      if (f_rate && viscous)
        fe_rate.noalias() +=
            (qp.area * tau) * Eigen::Map<const PointCoordinates>(s.material_rate.data())
                                  .lazyProduct(B.template rightCols<5>().transpose());
      if (gyroscopic) {
        // f_a = int N_a 2 rho h v dx'/dX dA with dx'/dX = (sum_b N_b,xi x'_b) / |A1|.
        const double coriolis = qp.area * qp.reference.coriolis;
        const Vec3 dv_dxi = V.lazyProduct(B.col(1));
        fe.noalias() += coriolis * dv_dxi * B.col(0).transpose();
        if (f_rate) fe_rate.noalias() += coriolis * dv_dxi * B.col(0).transpose();
        if (K && cC != 0)
          for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
              const double m = cC * coriolis * B(a, 0) * B(b, 1);
              for (int r = 0; r < 3; ++r) Ke(3 * a + r, 3 * b + r) += m;
            }
      }
      if (K) {
        Mat15 H = cK * s.hessian;
        if (cC != 0 && tau > 0) H += (cC * tau) * s.material;
        for (int b = 0; b < n; ++b) {
          T.middleCols<3>(3 * b) = B(b, 1) * H.middleCols<3>(0);
          for (int d = 1; d < 5; ++d)
            T.middleCols<3>(3 * b) += B(b, d + 1) * H.middleCols<3>(3 * d);
        }
        for (int a = 0; a < n; ++a) {
          row.noalias() = B(a, 1) * T.middleRows<3>(0);
          for (int d = 1; d < 5; ++d) row += B(a, d + 1) * T.middleRows<3>(3 * d);
          Ke.middleRows<3>(3 * a) += qp.area * row;
        }
      }
    }
    if (K) pattern_->add(*K, e, Ke, 1.0, &period_period[e]);
  };
  // Adds element e's forces to f (and f_rate).
  const auto scatter = [&](int e, const double* fe_in, const double* fe_rate_in) {
    const auto& c = mesh_.element_control_points(e);
    const auto& shift = mesh_.element_period_shifts(e);
    for (int a = 0; a < n; ++a) {
      f.segment<3>(3 * c[a]) += Eigen::Map<const Vec3>(fe_in + 3 * a);
      // The x force on a wrapped point also acts on the period (the force through the seam).
      if (shift[a] != 0) period_force[e] += shift[a] * fe_in[3 * a];
      if (f_rate) {
        f_rate->segment<3>(3 * c[a]) += Eigen::Map<const Vec3>(fe_rate_in + 3 * a);
        if (shift[a] != 0) period_force_rate[e] += shift[a] * fe_rate_in[3 * a];
      }
    }
  };
  if (K) {
    // With the tangent: the coloured loop, each element adding its block into K directly.
    colouring_->for_each_element([&](int e) {
      double fe[3 * kMaxElementPoints], fe_rate[3 * kMaxElementPoints];
      element(e, fe, fe_rate);
      scatter(e, fe, fe_rate);
    });
  } else {
    // The residual alone (most evaluations of the modified Newton): the elements in one
    // parallel loop into per-element buffers, then added in element order. One barrier instead
    // of one per colour; a colour's tens of elements were too little work to share (the second
    // core gained about 10 %, bench/RESULTS.md "trough: the FEM's parallel loops"). Element
    // order is fixed, so the bits do not depend on the threads either.
    std::vector<double> fe_all(static_cast<size_t>(ne) * 3 * n),
        fe_rate_all(f_rate ? fe_all.size() : 0);
#pragma omp parallel for schedule(static) if (ne >= ElementColouring::kMinParallelElements)
    for (int e = 0; e < ne; ++e)
      element(e, &fe_all[static_cast<size_t>(e) * 3 * n],
              f_rate ? &fe_rate_all[static_cast<size_t>(e) * 3 * n] : nullptr);
    for (int e = 0; e < ne; ++e)
      scatter(e, &fe_all[static_cast<size_t>(e) * 3 * n],
              f_rate ? &fe_rate_all[static_cast<size_t>(e) * 3 * n] : nullptr);
  }
  if (mesh_.periodic_x()) {
    f[mesh_.period_dof()] += ordered_sum(period_force);
    if (f_rate) (*f_rate)[mesh_.period_dof()] += ordered_sum(period_force_rate);
    if (K) pattern_->add_period_period(*K, ordered_sum(period_period));
  }
  const double alpha = material_.mass_damping_1_s;
  if (alpha > 0 && v) {
    const Eigen::VectorXd f_mass = alpha * (mass_ * (*v));
    f += f_mass;
    if (f_rate) *f_rate += f_mass;
  }
  if (alpha > 0 && K && cC != 0) *K += (cC * alpha) * mass_;
  return ordered_sum(energy);
}

Eigen::VectorXd BeltModel::traction_load(const Vec3& t) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (const auto& q : qp_) {
    const int n = static_cast<int>(mesh_.element_control_points(q.element).size());
    for (int a = 0; a < n; ++a) mesh_.scatter(f, q.element, a, q.area * q.shape[0][a] * t);
  }
  return f;
}

Eigen::VectorXd BeltModel::gravity_load(const Vec3& g) const {
  return traction_load(material_.mass_per_area() * g);
}

Eigen::VectorXd BeltModel::pressure_load(double p) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  const Eigen::VectorXd& X = mesh_.reference();
  for (const auto& q : qp_) {
    const int nc = static_cast<int>(mesh_.element_control_points(q.element).size());
    Vec3 A1 = Vec3::Zero(), A2 = Vec3::Zero();
    for (int a = 0; a < nc; ++a) {
      A1 += q.shape[1][a] * mesh_.element_point(X, q.element, a);
      A2 += q.shape[2][a] * mesh_.element_point(X, q.element, a);
    }
    const Vec3 n = A1.cross(A2).normalized();
    for (int a = 0; a < nc; ++a) mesh_.scatter(f, q.element, a, q.area * q.shape[0][a] * p * n);
  }
  return f;
}

Eigen::VectorXd BeltModel::end_line_load(int end, const Vec3& fpl) const {
  // On an open knot vector only the end row of control points is non-zero at xi = end; along
  // eta the line integral of N_j is exact with (p+1)-point Gauss per element.
  if (mesh_.periodic_x())
    throw std::logic_error(
        "BeltModel::end_line_load: a strip periodic in x has no ends; the axial force acts on "
        "the period (period_load)");
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  const auto& by = mesh_.basis_y();
  std::vector<double> gp, gw;
  gauss_legendre(by.degree() + 1, gp, gw);
  const int i = end == 0 ? 0 : mesh_.nx() - 1;
  const auto& b = by.breakpoints();
  for (int e = 0; e < by.elements(); ++e) {
    const double h = b[e + 1] - b[e];
    for (size_t k = 0; k < gp.size(); ++k) {
      const double eta = b[e] + 0.5 * h * (gp[k] + 1);
      const auto v = by.evaluate(e, eta);
      for (int a = 0; a <= by.degree(); ++a)
        f.segment<3>(3 * mesh_.cp(i, by.first_function(e) + a)) +=
            0.5 * h * gw[k] * v.d[0][a] * fpl;
    }
  }
  return f;
}

Eigen::VectorXd BeltModel::point_loads(const std::vector<BeltMesh::Sample>& at,
                                       const std::vector<Vec3>& forces) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (size_t k = 0; k < at.size(); ++k) {
    const int n = static_cast<int>(mesh_.element_control_points(at[k].element).size());
    for (int a = 0; a < n; ++a) mesh_.scatter(f, at[k].element, a, at[k].shape[0][a] * forces[k]);
  }
  return f;
}

Eigen::VectorXd BeltModel::period_load(double axial_force_N) const {
  if (!mesh_.periodic_x())
    throw std::logic_error("BeltModel::period_load: the strip is not periodic in x");
  // Potential -T P: the generalised force on the period is the axial force T itself.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  f[mesh_.period_dof()] = axial_force_N;
  return f;
}

std::vector<ShellPointState> BeltModel::point_states(const Eigen::VectorXd& x) const {
  std::vector<ShellPointState> out(qp_.size());
  for (size_t k = 0; k < qp_.size(); ++k) {
    const auto& qp = qp_[k];
    out[k] = evaluate_shell_point(kinematic_map(qp) * gather(x, qp.element), qp.reference, false);
  }
  return out;
}

}  // namespace beltlab::fem
