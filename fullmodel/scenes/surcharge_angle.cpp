#include "surcharge_angle.hpp"

#include <cmath>

#include "batch_means.hpp"
#include "checkpointer.hpp"
#include "core/error.hpp"

namespace beltlab::fullmodel {

SurchargeProfile::SurchargeProfile(const SurchargeProfileOptions& o) : o_(o) {
  const double length = o.x_max_m - o.x_min_m;
  if (!(length > 0) || !(o.slice_length_m > 0) || o.slice_length_m > length)
    throw InputError("surcharge_fit.slice_length = " + std::to_string(o.slice_length_m) +
                     " m: allowed (0, " + std::to_string(length) + "] m (the bed's length)");
  if (!(o.bin_width_m > 0) || !(o.half_range_m > 2 * o.bin_width_m))
    throw InputError("surcharge fit: bins of " + std::to_string(o.bin_width_m) +
                     " m do not fit the half width " + std::to_string(o.half_range_m) + " m");
  if (!(o.inner >= 0) || !(o.inner < o.outer) || !(o.outer <= 1))
    throw InputError("surcharge_fit.inner must be below surcharge_fit.outer, both in [0, 1]");
  slices_ = static_cast<int>(std::floor(length / o.slice_length_m));
  bins_ = 2 * static_cast<int>(std::ceil(o.half_range_m / o.bin_width_m));
  height_sum_.assign(static_cast<size_t>(slices_) * bins_, 0.0);
  count_.assign(height_sum_.size(), 0);
}

void SurchargeProfile::sample(const std::vector<Vec3>& x, const std::vector<double>& r) {
  const double length = o_.x_max_m - o_.x_min_m;
  const int half = bins_ / 2;
  std::vector<double> top(height_sum_.size(), -INFINITY);
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i].z() < o_.min_z_m) continue;
    double u = x[i].x() - o_.x_min_m;
    u -= length * std::floor(u / length);
    const int s = static_cast<int>(u / o_.slice_length_m);
    // Whole slices only: a remainder shorter than a slice at the end is left out.
    if (s >= slices_) continue;
    const int b = half + static_cast<int>(std::floor((x[i].y() - o_.centre_y_m) / o_.bin_width_m));
    if (b < 0 || b >= bins_) continue;
    double& t = top[static_cast<size_t>(s) * bins_ + b];
    t = std::max(t, x[i].z() + r[i]);
  }
  for (size_t k = 0; k < top.size(); ++k)
    if (std::isfinite(top[k])) height_sum_[k] += top[k], ++count_[k];
  ++samples_;
}

SurchargeFit SurchargeProfile::fit() const {
  SurchargeFit f;
  const int half = bins_ / 2;
  const double w = o_.bin_width_m;
  // |y| of bin b's centre on its side of the centre line.
  auto distance = [&](int b) { return std::abs((b - half + 0.5) * w); };
  for (int s = 0; s < slices_; ++s)
    for (int side : {-1, 1}) {
      // The flank's bins from the centre outwards.
      std::vector<int> flank;
      for (int j = 0; j < half; ++j) flank.push_back(side < 0 ? half - 1 - j : half + j);
      int outermost = -1;
      for (int j = 0; j < half; ++j)
        if (count_[static_cast<size_t>(s) * bins_ + flank[j]] > 0) outermost = j;
      if (outermost < 0) continue;
      const double width = distance(flank[outermost]) + 0.5 * w;
      double sy = 0, sh = 0, syy = 0, syh = 0;
      int n = 0;
      for (int j = 0; j <= outermost; ++j) {
        const size_t k = static_cast<size_t>(s) * bins_ + flank[j];
        const double y = distance(flank[j]);
        if (count_[k] == 0 || y < o_.inner * width || y > o_.outer * width) continue;
        const double h = height_sum_[k] / static_cast<double>(count_[k]);
        sy += y, sh += h, syy += y * y, syh += y * h, ++n;
      }
      if (n < 3) continue;
      // Signed: positive where the surface falls from the centre line outwards (a roof),
      // negative where it rises (a valley between ridges: no roof to speak of).
      const double rise = (n * syh - sy * sh) / (n * syy - sy * sy);
      f.flank_angles_deg.push_back(-std::atan(rise) * 180.0 / M_PI);
    }
  f.flanks_used = static_cast<int>(f.flank_angles_deg.size());
  if (f.flanks_used < 2)
    throw InputError("surcharge fit: " + std::to_string(f.flanks_used) + " of " +
                     std::to_string(2 * slices_) + " flanks span 3 bins or more in " +
                     std::to_string(samples_) + " samples (a bed too thin or narrow for bins of " +
                     std::to_string(w) + " m)");
  const MeanWithError m = mean_with_error(f.flank_angles_deg);
  f.angle_deg = m.mean;
  f.angle_std_error_deg = m.std_error;
  for (int b = 0; b < bins_; ++b) {
    double sum = 0;
    long long n = 0;
    for (int s = 0; s < slices_; ++s) {
      const size_t k = static_cast<size_t>(s) * bins_ + b;
      sum += height_sum_[k], n += count_[k];
    }
    if (n == 0) continue;
    f.profile_y_m.push_back(o_.centre_y_m + (b - half + 0.5) * w);
    f.profile_h_m.push_back(sum / static_cast<double>(n));
  }
  return f;
}

void SurchargeProfile::bind(Checkpointer& cp, const std::string& prefix) {
  cp.bind(prefix + "_height_sum", height_sum_);
  cp.bind(prefix + "_count", count_);
  cp.bind(prefix + "_samples", samples_);
}

void declare_surcharge_fit_keys(io::SceneSchema& s) {
  s.describe_section(
      "surcharge_fit",
      "the surcharge angle of the bed over the window (the dynamic angle of repose)");
  s.add(io::real_key("surcharge_fit.slice_length", "m", 0.1, 0.0, INFINITY,
                     "length along the belt of the slices fitted one by one", false));
  s.add(io::real_key("surcharge_fit.inner", "-", 0.2, 0.0, 1.0,
                     "inner end of each flank's fitted part (fraction of its width from the "
                     "centre line)"));
  s.add(io::real_key("surcharge_fit.outer", "-", 0.8, 0.0, 1.0,
                     "outer end of each flank's fitted part (fraction of its width)"));
  s.add(io::int_key("surcharge_fit.sample_every", 10, 1, 1000000,
                    "coupled steps of the window between samples of the bed's surface"));
}

namespace {
SurchargeProfileOptions window_options(const io::SceneConfig::View& root, double x_min,
                                       double x_max, const std::vector<double>& radii,
                                       double half_range, double min_z) {
  const auto f = root.sub("surcharge_fit");
  double d_mean = 0;
  for (double r : radii) d_mean += 2 * r / static_cast<double>(radii.size());
  SurchargeProfileOptions o;
  o.x_min_m = x_min;
  o.x_max_m = x_max;
  o.slice_length_m = f.real("slice_length");
  o.half_range_m = half_range;
  o.bin_width_m = d_mean;
  o.min_z_m = min_z;
  o.inner = f.real("inner");
  o.outer = f.real("outer");
  return o;
}
}  // namespace

SurchargeAngleWindow::SurchargeAngleWindow(const io::SceneConfig::View& root, double x_min,
                                           double x_max, const std::vector<double>& radii,
                                           double half_range, double min_z, Checkpointer& cp)
    : profile_(window_options(root, x_min, x_max, radii, half_range, min_z)),
      every_(root.sub("surcharge_fit").integer("sample_every")) {
  profile_.bind(cp, "surcharge");
  cp.bind("surcharge_calls", calls_);
}

void SurchargeAngleWindow::step(const std::vector<Vec3>& x, const std::vector<double>& r) {
  if (calls_++ % every_ == 0) profile_.sample(x, r);
}

void SurchargeAngleWindow::record(io::RunRecord& rec) const {
  if (profile_.samples() == 0) return;  // no window
  SurchargeFit f;
  try {
    f = profile_.fit();
  } catch (const InputError& e) {
    rec.warn(std::string("no surcharge angle: ") + e.what());
    return;
  }
  if (f.angle_deg <= 0)
    rec.warn("the bed's surface rises from the centre line outwards (mean flank angle " +
             std::to_string(f.angle_deg) +
             " deg): it has no roof, and its surcharge angle is the shape its loading gave it, "
             "not a slope its flow set");
  rec.set("surcharge_angle_deg", f.angle_deg, "deg");
  rec.set("surcharge_angle_std_error_deg", f.angle_std_error_deg, "deg");
  rec.set("surcharge_flanks", static_cast<long long>(f.flanks_used));
  rec.set_list("surcharge_flank_angles_deg", f.flank_angles_deg, "deg");
  auto& profile = rec.add_series("surcharge_profile", {"y", "surface_height"}, {"m", "m"});
  for (size_t k = 0; k < f.profile_y_m.size(); ++k)
    profile.append({f.profile_y_m[k], f.profile_h_m[k]});
}

}  // namespace beltlab::fullmodel
