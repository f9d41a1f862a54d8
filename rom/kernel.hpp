#pragma once
// Stationary anisotropic (ARD) correlation functions of a Gaussian process, written in terms of
// the scaled squared distance q = sum_d ((x_d - x'_d) / l_d)^2 (Rasmussen and Williams 2006,
// eqs. 4.9 and 4.17 with nu = 5/2; automatic relevance determination, section 5.1). Inputs are
// on the unit cube, so the length scales l_d are fractions of each input's range.
#include <Eigen/Dense>
#include <string>

namespace beltlab::rom {

enum class Kernel {
  kSquaredExponential,  // r = exp(-q / 2): infinitely differentiable sample paths
  kMatern52,            // r = (1 + t + t^2 / 3) exp(-t), t = sqrt(5 q): twice differentiable
};

/// "squared_exponential" or "matern52" (the names in files); InputError for another value.
std::string kernel_name(Kernel kernel);
/// The kernel of a name written by kernel_name; InputError naming `what` otherwise.
Kernel kernel_from_name(const std::string& name, const std::string& what);

/// The correlation r(q).
double correlation(Kernel kernel, double q);
/// The slope g(q) = -2 dr/dq, which gives every derivative the GP needs:
/// dr/dx_d = -g (x_d - x'_d) / l_d^2 and dr/d(log l_d) = g ((x_d - x'_d) / l_d)^2.
double correlation_slope(Kernel kernel, double q);

/// r(q) for every entry, in place (vectorised, no temporaries: the batch predictions' kernel
/// matrix).
void correlation_in_place(Kernel kernel, Eigen::MatrixXd& q);

/// The matrix of squared distances between the rows of a (n x D) and of b (m x D), both already
/// divided by the length scales, into q (resized to n x m only if its size differs):
/// q_ij = |a_i - b_j|^2, computed as differences (exactly zero for equal points, where the
/// expanded |a|^2 + |b|^2 - 2 a.b would leave rounding).
void squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd* q);
Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// sf2 r(|a_i - b_j|^2) into q (n x m), in chunks of rows of a compile-time length: the
/// distances, the correlation and the product by sf2 of a chunk in one pass (the batch path's
/// kernel matrix). Entry by entry the same arithmetic as squared_distances, correlation_in_place
/// and the product by sf2 but for the exponential: the division-free one of
/// vector_exponential.hpp, within 1 ulp of Eigen's (the fit's kernel matrices keep Eigen's, so
/// that a fit does not depend on this path).
void covariance_rows(Kernel kernel, double sf2, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     Eigen::MatrixXd* q);

}  // namespace beltlab::rom
