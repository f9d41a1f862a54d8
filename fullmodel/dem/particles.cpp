#include "particles.hpp"

#include <cmath>

namespace beltlab::dem {

void ParticleArrays::reserve(size_t n) {
  for (auto* v : {&position, &velocity, &omega, &force, &torque}) v->reserve(n);
  for (auto* v : {&radius, &mass, &inv_mass, &inv_inertia}) v->reserve(n);
  material.reserve(n);
  id.reserve(n);
}

size_t ParticleArrays::add(const Vec3& x, const Vec3& v, const Vec3& w, double r, double density,
                           int mat) {
  position.push_back(x);
  velocity.push_back(v);
  omega.push_back(w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  const double m = density * 4.0 / 3.0 * M_PI * r * r * r;
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  material.push_back(mat);
  id.push_back(next_id_++);
  return size() - 1;
}

template <class T>
static void apply(std::vector<T>& v, const std::vector<int>& new_to_old) {
  std::vector<T> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = v[new_to_old[k]];
  v.swap(out);
}

void ParticleArrays::permute(const std::vector<int>& p) {
  apply(position, p);
  apply(velocity, p);
  apply(omega, p);
  apply(force, p);
  apply(torque, p);
  apply(radius, p);
  apply(mass, p);
  apply(inv_mass, p);
  apply(inv_inertia, p);
  apply(material, p);
  apply(id, p);
}

void ParticleArrays::scale_density(double factor) {
  for (size_t i = 0; i < size(); ++i) {
    mass[i] *= factor;
    inv_mass[i] /= factor;
    inv_inertia[i] /= factor;
  }
}

double ParticleArrays::total_mass() const {
  double m = 0;
  for (double x : mass) m += x;
  return m;
}

}  // namespace beltlab::dem
