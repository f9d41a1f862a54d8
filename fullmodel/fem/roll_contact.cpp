#include "roll_contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace beltlab::fem {

RollContact::RollContact(const BeltModel& model, std::vector<IdlerRoll> rolls,
                         ContactParameters params)
    : model_(model),
      rolls_(std::move(rolls)),
      p_(params),
      half_thickness_(0.5 * model.material().thickness_m) {
  for (const IdlerRoll& roll : rolls_)
    spheres_.push_back({roll.inner_end + 0.5 * roll.length_m * roll.axis,
                        std::hypot(0.5 * roll.length_m, roll.radius_m) + half_thickness_});
  const size_t nq = model_.quadrature().size();
  slip_.assign(rolls_.size() * nq, 0.0);
  const auto& mesh = model_.mesh();
  committed_ = point_positions(mesh.reference());
  committed_tangent_ = point_tangents(mesh.reference());
  committed_period_ = mesh.period(mesh.reference());
  for (const Vec3& t : committed_tangent_) a1_norm_.push_back(t.norm());
  build_rows();
  transport_history(0);
  set_period_origin(mesh.x0());
}

void RollContact::build_rows() {
  const auto& qps = model_.quadrature();
  std::vector<int> order(qps.size());
  for (size_t k = 0; k < qps.size(); ++k) order[k] = static_cast<int>(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return qps[a].eta != qps[b].eta ? qps[a].eta < qps[b].eta : qps[a].xi < qps[b].xi;
  });
  // The points of one row share eta to the bit (the same element row and Gauss point); the
  // tolerance only guards against a future quadrature that computes eta per element.
  const double tol = 1e-9 * std::max(1.0, model_.mesh().width());
  row_.assign(qps.size(), 0);
  position_in_row_.assign(qps.size(), 0);
  for (size_t i = 0; i < order.size(); ++i) {
    if (i == 0 || qps[order[i]].eta - qps[order[i - 1]].eta > tol) rows_.emplace_back();
    row_[order[i]] = static_cast<int>(rows_.size()) - 1;
    position_in_row_[order[i]] = static_cast<int>(rows_.back().size());
    rows_.back().push_back(order[i]);
  }
}

const RollContact::UpwindStencil& RollContact::upwind_stencil(double distance) {
  for (const auto& s : stencils_)
    if (s.distance_m == distance) return s;
  UpwindStencil& s = stencils_[next_stencil_];
  next_stencil_ = 1 - next_stencil_;
  const auto& qps = model_.quadrature();
  const size_t nq = qps.size();
  const auto& mesh = model_.mesh();
  const bool periodic = mesh.periodic_x();
  const double L = mesh.length();
  s.distance_m = distance;
  s.lo.resize(nq);
  s.hi.resize(nq);
  s.w.resize(nq);
  for (size_t k = 0; k < nq; ++k) {
    // The material at X_k now was at X_k - d; X runs at v / |A1|, as in the shell's transport
    // term (docs/fem.md).
    const double d = distance / a1_norm_[k];
    const auto& row = rows_[row_[k]];
    const long m = static_cast<long>(row.size());
    // X of the j-th point of the row, j taken periodically (an image one period on) or clamped
    // to the row (open ends: the upstream end keeps its own history).
    auto wrap = [&](long j) { return periodic ? ((j % m) + m) % m : std::clamp(j, 0L, m - 1); };
    auto X = [&](long j) {
      const double shift = periodic ? L * static_cast<double>((j - wrap(j)) / m) : 0.0;
      return qps[row[wrap(j)]].xi + shift;
    };
    const double t = qps[k].xi - d;
    long j = position_in_row_[k];
    while (j > -m && X(j) > t) --j;
    while (j < 2 * m && X(j + 1) < t) ++j;
    const double span = X(j + 1) - X(j);
    s.w[k] = span > 0 ? std::clamp((t - X(j)) / span, 0.0, 1.0) : 0.0;
    s.lo[k] = row[wrap(j)];
    s.hi[k] = row[wrap(j + 1)];
  }
  return s;
}

void RollContact::transport_history(double distance) {
  const size_t nq = committed_.size(), nr = rolls_.size();
  slip_now_.resize(slip_.size());
  committed_now_.resize(nq);
  if (distance == 0) {
    slip_now_ = slip_;
    committed_now_ = committed_;
    return;
  }
  const UpwindStencil& s = upwind_stencil(distance);
  // Each entry is written once from the committed state: in parallel, the same bits.
#pragma omp parallel
  {
#pragma omp for schedule(static) nowait
    for (size_t k = 0; k < nq; ++k)
      committed_now_[k] = committed_[k] - (distance / a1_norm_[k]) * committed_tangent_[k];
#pragma omp for schedule(static)
    for (size_t rk = 0; rk < nr * nq; ++rk) {
      const size_t base = rk - rk % nq, k = rk % nq;
      slip_now_[rk] = (1 - s.w[k]) * slip_[base + s.lo[k]] + s.w[k] * slip_[base + s.hi[k]];
    }
  }
}

void RollContact::begin_step(double dt, double evaluation_fraction) {
  const double v = model_.belt_speed();
  commit_transport_m_ = v * dt;
  transport_history(v * evaluation_fraction * dt);
}

void RollContact::set_period_origin(double x) {
  const auto& mesh = model_.mesh();
  period_origin_ = x;
  period_fraction_.clear();
  for (const auto& r : rolls_) {
    const double xc = (r.inner_end + 0.5 * r.length_m * r.axis).x();
    period_fraction_.push_back(mesh.periodic_x() ? (xc - x) / mesh.length() : 0.0);
  }
}

RollContact::ImageOffset RollContact::image_offset(int r, double xp, double P) const {
  if (!model_.mesh().periodic_x()) return {};
  const auto& mesh = model_.mesh();
  const double c = period_fraction_[r];
  // The roll moves with the period; the belt point is taken at its image nearest the roll.
  const double roll_shift = c * (P - mesh.length());
  const double roll_x = period_origin_ + c * P;
  const double m = std::round((xp - roll_x) / P);
  return {roll_shift + m * P, c + m};
}

RollContact::Relative RollContact::relative(int r, int k, const Vec3& xp, double P) const {
  Relative out{xp, committed_now_[k], 0.0};
  if (!model_.mesh().periodic_x()) return out;
  const auto img = image_offset(r, xp.x(), P);
  out.x.x() -= img.offset;
  // The same image at the committed state (the image cannot change within one contact).
  const auto& mesh = model_.mesh();
  const double c = period_fraction_[r], m = img.d_dP - c;
  out.committed.x() -= c * (committed_period_ - mesh.length()) + m * committed_period_;
  out.d_dP = -img.d_dP;
  return out;
}

std::vector<Vec3> RollContact::point_positions(const Eigen::VectorXd& x) const {
  return interpolate_points(x, 0);
}

std::vector<Vec3> RollContact::point_tangents(const Eigen::VectorXd& x) const {
  return interpolate_points(x, 1);
}

namespace {
/// sum_a N[a] cp[a]: a point (or derivative) of an element from its n control points. The one
/// formula of interpolate_points and of the roll contact's near elements, so both give the
/// same bits.
Vec3 combine(const double* N, const Vec3* cp, int n) {
  Vec3 p = Vec3::Zero();
  for (int a = 0; a < n; ++a) p += N[a] * cp[a];
  return p;
}
}  // namespace

std::vector<Vec3> RollContact::interpolate_points(const Eigen::VectorXd& x, int derivative) const {
  const auto& qps = model_.quadrature();
  const auto& mesh = model_.mesh();
  const int n = model_.points_per_element();
  std::vector<Vec3> out(qps.size());
  // Element by element (its points are e n ... (e + 1) n - 1, BeltModel): the control points
  // gathered once for the element's n points.
  const int ne = mesh.elements();
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    Vec3 cp[BeltModel::kMaxElementPoints];
    for (int a = 0; a < n; ++a) cp[a] = mesh.element_point(x, e, a);
    for (int k = e * n; k < (e + 1) * n; ++k)
      out[k] = combine(model_.point_shapes(k) + derivative * n, cp, n);
  }
  return out;
}

RollContact::ElementBound RollContact::element_bound(const Eigen::VectorXd& x, int e,
                                                     Vec3* cp) const {
  const auto& mesh = model_.mesh();
  const int n = model_.points_per_element();
  Vec3 centre = Vec3::Zero();
  for (int a = 0; a < n; ++a) centre += (cp[a] = mesh.element_point(x, e, a));
  centre /= n;
  double radius = 0;
  for (int a = 0; a < n; ++a) radius = std::max(radius, (cp[a] - centre).norm());
  return {centre, radius};
}

bool RollContact::within_reach(int r, const ElementBound& b, double P) const {
  const BoundingSphere& s = spheres_[r];
  // A point of the element taken at another periodic image than its centre lies about half a
  // period from the roll, beyond its bound if P/2 exceeds the bound plus the element's
  // diameter; otherwise the element is not skipped.
  const double reach = s.radius_m + b.radius_m;
  const bool images_apart = !model_.mesh().periodic_x() || 0.5 * P > s.radius_m + 2 * b.radius_m;
  if (!images_apart) return true;
  // The image moves x only: beyond reach in y and z alone is beyond it, decided before the
  // image's division and rounding (the x term can only add to the distance; at the bound
  // itself the control points' hull leaves slack, so no point there touches).
  const double dy = b.centre.y() - s.centre.y(), dz = b.centre.z() - s.centre.z();
  if (dy * dy + dz * dz > reach * reach) return false;
  // The element's centre in the roll's frame.
  Vec3 at = b.centre;
  at.x() -= image_offset(r, b.centre.x(), P).offset;
  return (at - s.centre).squaredNorm() <= reach * reach;
}

RollContact::PointForce RollContact::point_force(int r, int k, const Vec3& x,
                                                 const Vec3& x_committed) const {
  PointForce pf;
  const IdlerRoll& roll = rolls_[r];
  const BoundingSphere& sphere = bounding_sphere(r);
  if ((x - sphere.centre).squaredNorm() > sphere.radius_m * sphere.radius_m) return pf;
  const auto D = roll.distance(x);
  const double g = D.d - half_thickness_;
  if (g >= 0) return pf;
  pf.active = true;
  pf.s = D.s;
  const double w = model_.quadrature()[k].area, kn = p_.normal_penalty_Pa_m;
  const double p = -kn * g;
  pf.F = w * p * D.n;
  pf.dF = w * (-kn * D.n * D.n.transpose() + p * D.H);
  if (p_.friction > 0) {
    const Vec3& a = roll.axis;
    const size_t nq = model_.quadrature().size();
    const double ut = slip_now_[r * nq + k] + (x - x_committed).dot(a);
    const double kt = p_.tangential_penalty_Pa_m, cap = p_.friction * p;
    pf.u_t = ut;
    if (std::abs(kt * ut) <= cap) {
      pf.F -= w * kt * ut * a;
      pf.dF -= w * kt * a * a.transpose();
    } else {
      const double sg = ut > 0 ? 1.0 : -1.0;
      pf.slip = true;
      pf.F -= w * cap * sg * a;
      pf.dF += w * p_.friction * sg * kn * a * D.n.transpose();
    }
  }
  return pf;
}

void RollContact::add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K,
                      bool& symmetric, double tangent_scale) const {
  const auto& qps = model_.quadrature();
  const auto& mesh = model_.mesh();
  const bool periodic = mesh.periodic_x();
  const double P = mesh.period(x);
  // Element by element, added in a fixed order (the colours' with the tangent, element order
  // without), so that the sums do not depend on the number of threads; what all elements share
  // is summed per element, then in element order.
  const int ne = mesh.elements(), ppe = model_.points_per_element();
  std::vector<double> scale(ne, 0.0), period_force(ne, 0.0), period_period(ne, 0.0);
  std::vector<char> slipping(ne, 0);
  // Element e's contact forces into fe (3 n, zeroed by the caller) and, with Kp, its tangent
  // blocks into *Kp; returns whether any of its points touches a roll.
  const int n = ppe;
  const auto element = [&](int e, double* fe, SparseMatrix* Kp) {
    bool touching = false;
    // The points' positions are needed only where a roll is within the element's reach.
    Vec3 cp[BeltModel::kMaxElementPoints];
    const ElementBound bound = element_bound(x, e, cp);
    Vec3 pos_e[BeltModel::kMaxElementPoints];
    bool have_points = false;
    for (size_t r = 0; r < rolls_.size(); ++r) {
      if (!within_reach(static_cast<int>(r), bound, P)) continue;
      if (!have_points) {
        for (int k = 0; k < ppe; ++k) pos_e[k] = combine(model_.point_shapes(e * ppe + k), cp, n);
        have_points = true;
      }
      for (int k = e * ppe; k < (e + 1) * ppe; ++k) {
        const Relative rel = relative(static_cast<int>(r), k, pos_e[k - e * ppe], P);
        const PointForce pf = point_force(static_cast<int>(r), k, rel.x, rel.committed);
        if (!pf.active) continue;
        touching = true;
        scale[e] += pf.F.norm();
        if (pf.slip) slipping[e] = 1;
        const auto& q = qps[k];
        for (int a = 0; a < n; ++a) Eigen::Map<Vec3>(fe + 3 * a) -= q.shape[0][a] * pf.F;
        // Periodic: the point's x in the roll frame is sum N_a (x_a + s_a P) - offset(P), so
        // its x force acts on P with sum N_a s_a - d offset/dP, and each local point's
        // coefficient for the tangent is s_a - d offset/dP (sum N_a = 1).
        std::vector<double> shifts;
        if (periodic) {
          shifts = mesh.element_period_shifts(e);
          double dxdP = 0;
          for (int a = 0; a < n; ++a) {
            dxdP += q.shape[0][a] * shifts[a];
            shifts[a] += rel.d_dP;
          }
          period_force[e] -= (dxdP + rel.d_dP) * pf.F.x();
        }
        if (!Kp) continue;
        Eigen::MatrixXd Ke(3 * n, 3 * n);
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b)
            Ke.block<3, 3>(3 * a, 3 * b) = -q.shape[0][a] * q.shape[0][b] * pf.dF;
        if (periodic)
          model_.pattern().add(*Kp, e, Ke, tangent_scale, shifts, &period_period[e]);
        else
          model_.pattern().add(*Kp, e, Ke, tangent_scale);
      }
    }
    return touching;
  };
  const auto scatter = [&](int e, const double* fe) {
    const auto& c = mesh.element_control_points(e);
    for (int a = 0; a < n; ++a) f.segment<3>(3 * c[a]) += Eigen::Map<const Vec3>(fe + 3 * a);
  };
  if (K) {
    model_.colouring().for_each_element([&](int e) {
      double fe[3 * BeltModel::kMaxElementPoints] = {};
      if (element(e, fe, K)) scatter(e, fe);
    });
  } else {
    // The residual alone: the elements in one parallel loop into per-element buffers, then
    // added in element order (as BeltModel::internal_forces): a station's rolls touch a few
    // elements, so the coloured loop's barriers cost more than the work they shared.
    std::vector<double> fe_all(static_cast<size_t>(ne) * 3 * n, 0.0);
    std::vector<char> touching(ne, 0);
#pragma omp parallel for schedule(static) if (ne >= ElementColouring::kMinParallelElements)
    for (int e = 0; e < ne; ++e)
      touching[e] = element(e, &fe_all[static_cast<size_t>(e) * 3 * n], nullptr);
    for (int e = 0; e < ne; ++e)
      if (touching[e]) scatter(e, &fe_all[static_cast<size_t>(e) * 3 * n]);
  }
  if (periodic) {
    f[mesh.period_dof()] += ordered_sum(period_force);
    if (K) model_.pattern().add_period_period(*K, ordered_sum(period_period));
  }
  if (std::find(slipping.begin(), slipping.end(), 1) != slipping.end()) symmetric = false;
  scale_ = ordered_sum(scale);
}

void RollContact::commit(const Eigen::VectorXd& x) {
  const auto pos = point_positions(x);
  const size_t nq = pos.size();
  const double P = model_.mesh().period(x);
  // The history carried over the whole step; the evaluations below read it, the loop writes
  // the new one into slip_.
  transport_history(commit_transport_m_);
  // Every (roll, point) pair writes its own slip: in parallel, the same bits at any thread
  // count. Element by element, the rolls out of an element's reach skipped (add()).
  if (p_.friction > 0) {
    const int ne = model_.mesh().elements(), ppe = model_.points_per_element();
#pragma omp parallel for schedule(static)
    for (int e = 0; e < ne; ++e) {
      Vec3 cp[BeltModel::kMaxElementPoints];
      const ElementBound bound = element_bound(x, e, cp);
      for (size_t r = 0; r < rolls_.size(); ++r) {
        const bool reach = within_reach(static_cast<int>(r), bound, P);
        for (int k = e * ppe; k < (e + 1) * ppe; ++k) {
          double& s = slip_[r * nq + k];
          if (!reach) {
            s = 0;  // out of reach: not touching
            continue;
          }
          const Relative rel = relative(static_cast<int>(r), k, pos[k], P);
          const PointForce pf = point_force(static_cast<int>(r), k, rel.x, rel.committed);
          if (!pf.active)
            s = 0;
          else if (!pf.slip)
            s = pf.u_t;
          else {
            const double cap =
                p_.friction * pf.F.dot(rolls_[r].distance(rel.x).n) / model_.quadrature()[k].area;
            s = (pf.u_t > 0 ? 1.0 : -1.0) * cap / p_.tangential_penalty_Pa_m;
          }
        }
      }
    }
  }
  committed_ = pos;
  committed_tangent_ = point_tangents(x);
  committed_period_ = P;
  commit_transport_m_ = 0;
  transport_history(0);
}

void RollContact::restore_committed_state(CommittedState state) {
  if (state.slip.size() != slip_.size() || state.positions.size() != committed_.size() ||
      state.tangents.size() != committed_.size())
    throw std::invalid_argument(
        "RollContact::restore_committed_state: " + std::to_string(state.slip.size()) + " slips, " +
        std::to_string(state.positions.size()) + " points and " +
        std::to_string(state.tangents.size()) + " tangents for " + std::to_string(slip_.size()) +
        " and " + std::to_string(committed_.size()));
  slip_ = std::move(state.slip);
  committed_ = std::move(state.positions);
  committed_tangent_ = std::move(state.tangents);
  committed_period_ = state.period;
  commit_transport_m_ = 0;
  transport_history(0);
}

std::vector<RollForces> RollContact::roll_forces(const Eigen::VectorXd& x) const {
  const auto pos = point_positions(x);
  const double P = model_.mesh().period(x);
  std::vector<RollForces> out(rolls_.size());
  const int ne = model_.mesh().elements(), ppe = model_.points_per_element();
  std::vector<ElementBound> bound(ne);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    Vec3 cp[BeltModel::kMaxElementPoints];
    bound[e] = element_bound(x, e, cp);
  }
  // One roll per iteration, its points summed in order (element e's points are e ppe ... (e +
  // 1) ppe - 1), the elements out of its reach skipped: the same bits at any thread count.
  // (Serial, this was the main thread's alone at each measured FEM step.)
#pragma omp parallel for schedule(static)
  for (size_t r = 0; r < rolls_.size(); ++r) {
    const auto& roll = rolls_[r];
    Vec3 inner = Vec3::Zero(), outer = Vec3::Zero();
    for (int e = 0; e < ne; ++e) {
      if (!within_reach(static_cast<int>(r), bound[e], P)) continue;
      for (int k = e * ppe; k < (e + 1) * ppe; ++k) {
        const Relative rel = relative(static_cast<int>(r), k, pos[k], P);
        const PointForce pf = point_force(static_cast<int>(r), k, rel.x, rel.committed);
        if (!pf.active) continue;
        const Vec3 F = -pf.F;  // on the roll
        const Vec3 Fr = F - F.dot(roll.axis) * roll.axis;
        // Lever rule: a force at axial position s loads the bearings as a simply supported
        // shaft.
        const double xi = std::clamp(pf.s / roll.length_m, 0.0, 1.0);
        inner += (1 - xi) * Fr;
        outer += xi * Fr;
        out[r].total += F;
        ++out[r].contact_points;
      }
    }
    out[r].axial_N = out[r].total.dot(roll.axis);
    out[r].normal_N = (out[r].total - out[r].axial_N * roll.axis).norm();
    out[r].bearing_inner_N = inner.norm();
    out[r].bearing_outer_N = outer.norm();
  }
  return out;
}

std::vector<double> RollContact::min_gaps(const Eigen::VectorXd& x) const {
  const auto pos = point_positions(x);
  const double P = model_.mesh().period(x);
  std::vector<double> out(rolls_.size(), INFINITY);
  for (size_t r = 0; r < rolls_.size(); ++r)
    for (size_t k = 0; k < pos.size(); ++k) {
      const Vec3 p = relative(static_cast<int>(r), static_cast<int>(k), pos[k], P).x;
      out[r] = std::min(out[r], rolls_[r].distance(p).d - half_thickness_);
    }
  return out;
}

}  // namespace beltlab::fem
