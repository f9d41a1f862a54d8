#include "bulk_contact_load.hpp"

#include <stdexcept>
#include <string>

namespace beltlab::coupling {

BulkContactLoad::BulkContactLoad(const fem::BeltModel& model,
                                 const std::vector<fem::BeltMesh::Sample>& nodes)
    : model_(model), samples_(nodes) {}

void BulkContactLoad::set(std::vector<Vec3> forces, std::vector<Eigen::Matrix3d> stiffness,
                          std::vector<Vec3> reference_positions) {
  if (forces.size() != samples_.size() || stiffness.size() != samples_.size() ||
      reference_positions.size() != samples_.size())
    throw std::invalid_argument("BulkContactLoad::set: one value per surface node expected");
  force_ = std::move(forces);
  stiffness_ = std::move(stiffness);
  reference_ = std::move(reference_positions);
  active_.clear();
  scale_ = 0;
  for (size_t k = 0; k < samples_.size(); ++k)
    if (force_[k].squaredNorm() > 0 || stiffness_[k].squaredNorm() > 0) {
      active_.push_back(static_cast<int>(k));
      scale_ += force_[k].norm();
    }
}

void BulkContactLoad::save_state(io::BinaryWriter& out) const {
  out(force_);
  out(stiffness_);
  out(reference_);
}

void BulkContactLoad::load_state(io::BinaryReader& in) {
  std::vector<Vec3> forces, reference;
  std::vector<Eigen::Matrix3d> stiffness;
  in(forces);
  in(stiffness);
  in(reference);
  if (forces.size() != samples_.size() || stiffness.size() != samples_.size() ||
      reference.size() != samples_.size())
    in.fail("the bulk load has " + std::to_string(forces.size()) + " nodes, the belt surface " +
            std::to_string(samples_.size()));
  set(std::move(forces), std::move(stiffness), std::move(reference));
}

bool BulkContactLoad::predicted(int k, const Eigen::VectorXd& x, Vec3& F) const {
  F = force_[k] - stiffness_[k] * (model_.mesh().point(x, samples_[k]) - reference_[k]);
  // A contact pushes, never pulls: where the prediction would reverse the window's force
  // (the belt moved away faster than the bulk followed), the node is unloaded.
  if (F.dot(force_[k]) > 0) return true;
  F.setZero();
  return false;
}

std::vector<Vec3> BulkContactLoad::node_forces(const Eigen::VectorXd& x) const {
  std::vector<Vec3> out(samples_.size(), Vec3::Zero());
  for (int k : active_) predicted(k, x, out[k]);
  return out;
}

void BulkContactLoad::add(const Eigen::VectorXd& x, Eigen::VectorXd& f, fem::SparseMatrix* K,
                          bool& symmetric, double tangent_scale) const {
  const auto& mesh = model_.mesh();
  Eigen::MatrixXd Ke;
  for (int k : active_) {
    const auto& s = samples_[k];
    const auto& cps = mesh.element_control_points(s.element);
    const auto& N = s.shape[0];
    Vec3 F;
    if (!predicted(k, x, F)) continue;
    // The bulk load is external; as a contribution it enters with the internal force's sign.
    for (size_t a = 0; a < cps.size(); ++a) f.segment<3>(3 * cps[a]) -= N[a] * F;
    if (!K || stiffness_[k].squaredNorm() == 0) continue;
    const int n = static_cast<int>(cps.size());
    Ke.setZero(3 * n, 3 * n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) Ke.block<3, 3>(3 * a, 3 * b) = (N[a] * N[b]) * stiffness_[k];
    model_.pattern().add(*K, s.element, Ke, tangent_scale);
  }
}

}  // namespace beltlab::coupling
