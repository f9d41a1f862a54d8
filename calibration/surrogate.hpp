#pragma once
// A noise-aware polynomial response surface per calibration target: linear, linear + squares, or
// full quadratic in the normalised parameters x in [0, 1]^dim, fitted by weighted least squares
// to individual DEM runs. Its noise variance is the larger of the pooled replicate scatter and the
// residual variance of the fit (which also holds any lack of fit), so the surrogate's own
// prediction error, sigma^2 f(x)' (F'WF)^-1 f(x), is not optimistic.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace beltlab::calibration {

enum class Basis { Linear, Squares, Quadratic };
const char* basis_name(Basis b);
int basis_terms(Basis b, int dim);

class Surrogate {
 public:
  Surrogate() = default;
  Surrogate(int dim, Basis basis, std::vector<double> coefficients);  // known model (tests)
  /// Parameters that cannot affect this target (none of their pairs is in its scene) get no
  /// terms: the fit would otherwise read noise as a dependence. Default: all active.
  void set_active(std::vector<bool> active) { active_ = std::move(active); }
  const std::vector<bool>& active() const { return active_; }
  int active_dim() const;
  int dim() const { return dim_; }
  Basis basis() const { return basis_; }
  const std::vector<double>& coefficients() const { return c_; }
  /// Terms: 1, x_i, then x_i^2 (Squares, Quadratic), then x_i x_j for i < j (Quadratic).
  /// (Over the active parameters only.)
  template <class T>
  T evaluate(const T* x) const {
    T v = T(c_[0]);
    size_t k = 1;
    for (int i = 0; i < dim_; ++i)
      if (on(i)) v += c_[k++] * x[i];
    if (basis_ == Basis::Linear) return v;
    for (int i = 0; i < dim_; ++i)
      if (on(i)) v += c_[k++] * x[i] * x[i];
    if (basis_ == Basis::Squares) return v;
    for (int i = 0; i < dim_; ++i)
      for (int j = i + 1; j < dim_; ++j)
        if (on(i) && on(j)) v += c_[k++] * x[i] * x[j];
    return v;
  }
  double predict(const std::vector<double>& x) const { return evaluate(x.data()); }
  /// Standard deviation of the fitted mean at x (0 for a known model).
  double predict_sd(const std::vector<double>& x) const;
  Eigen::VectorXd features(const std::vector<double>& x) const;

  struct FitReport {
    bool ok = false;
    std::string message;
    int runs = 0, dof = 0;
    double replicate_sd = -1;  // pooled per-run scatter of replicates; -1: no replicates
    double residual_sd = 0;    // root mean square weighted residual, dof-corrected
    double noise_sd = 0;       // the per-run noise used: max of the two
  };
  /// Fits to runs (x_k, y_k) with weights w_k in (0, 1] (locality; 1: all equal). `group` gives
  /// replicates of the same point the same id (for the pooled replicate scatter). Chooses the
  /// richest basis that leaves at least 2 residual degrees of freedom.
  FitReport fit(int dim, const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                const std::vector<double>& w, const std::vector<int>& group);
  const FitReport& report() const { return report_; }

 private:
  bool on(int i) const { return active_.empty() || active_[i]; }
  int dim_ = 0;
  std::vector<bool> active_;
  Basis basis_ = Basis::Linear;
  std::vector<double> c_;
  Eigen::MatrixXd cov_;  // covariance of the coefficients
  FitReport report_;
};

}  // namespace beltlab::calibration
