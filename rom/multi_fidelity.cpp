#include "multi_fidelity.hpp"

#include <cmath>

#include "core/error.hpp"
#include "rom/enum_names.hpp"
#include "rom/gaussian_process_hdf5.hpp"
#include "rom/hdf5_arrays.hpp"

namespace beltlab::rom {

namespace {

const char* const kFormat = "beltlab-cokriging-1";

// In the order of ScaleFactorForm's values.
constexpr const char* kScaleFactorNames[] = {"constant", "linear"};

int scale_terms(ScaleFactorForm form, int dimension) {
  return form == ScaleFactorForm::kConstant ? 1 : 1 + dimension;
}

// g(x) of rho(x) = g(x)^T rho_coefficients: the constant or linear basis.
MeanBasis scale_basis(ScaleFactorForm form) {
  return form == ScaleFactorForm::kConstant ? MeanBasis::kConstant : MeanBasis::kLinear;
}

// F(x) = [mu_coarse(x) g(x)^T, h_delta(x)^T] at the rows of x.
Eigen::MatrixXd fine_basis(ScaleFactorForm form, MeanBasis difference_basis,
                           const Eigen::MatrixXd& x, const Eigen::VectorXd& coarse_mean) {
  const Eigen::MatrixXd hd = basis_rows(difference_basis, x);
  const int g = scale_terms(form, static_cast<int>(x.cols()));
  Eigen::MatrixXd f(x.rows(), g + hd.cols());
  f.leftCols(g) = coarse_mean.asDiagonal() * basis_rows(scale_basis(form), x);
  f.rightCols(hd.cols()) = hd;
  return f;
}

}  // namespace

std::string scale_factor_name(ScaleFactorForm form) {
  return name_or_error(form, kScaleFactorNames, "co-kriging scale factor");
}

ScaleFactorForm scale_factor_from_name(const std::string& name, const std::string& what) {
  return value_or_error<ScaleFactorForm>(name, kScaleFactorNames, "scale factor", what);
}

bool CoKrigingOptions::IsValid(std::string* why) const {
  try {
    (void)scale_factor_name(scale_factor);
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  if (coarse.mean_basis == MeanBasis::kExplicit || difference.mean_basis == MeanBasis::kExplicit) {
    if (why)
      *why =
          "co-kriging options: the coarse and difference mean bases must be built in (zero, "
          "constant or linear); rho's terms are added to the difference basis";
    return false;
  }
  return coarse.IsValid(why) && difference.IsValid(why);
}

CoKriging CoKriging::fit(const TrainingData& coarse, const TrainingData& fine,
                         const CoKrigingOptions& options, CoKrigingSummary* summary) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (coarse.x.cols() != fine.x.cols())
    throw InputError("co-kriging: coarse runs have " + std::to_string(coarse.x.cols()) +
                     " inputs, fine runs " + std::to_string(fine.x.cols()));
  check_training_data(fine, MeanBasis::kZero, "co-kriging fine data");
  CoKrigingSummary out;
  GaussianProcess coarse_gp = GaussianProcess::fit(coarse, options.coarse, &out.coarse);
  // delta's data: the fine runs with the basis F at their inputs, mu_coarse from the coarse GP.
  TrainingData difference = fine;
  difference.h = fine_basis(options.scale_factor, options.difference.mean_basis, fine.x,
                            coarse_gp.predict_batch(fine.x).mean);
  GaussianProcessOptions difference_options = options.difference;
  difference_options.mean_basis = MeanBasis::kExplicit;
  GaussianProcess difference_gp =
      GaussianProcess::fit(difference, difference_options, &out.difference);
  if (summary) *summary = std::move(out);
  return CoKriging(std::move(coarse_gp), std::move(difference_gp), options.scale_factor,
                   options.difference.mean_basis);
}

CoKriging::CoKriging(GaussianProcess coarse, GaussianProcess difference,
                     ScaleFactorForm scale_factor, MeanBasis difference_basis)
    : coarse_(std::move(coarse)),
      difference_(std::move(difference)),
      form_(scale_factor),
      difference_basis_(difference_basis) {
  (void)scale_factor_name(form_);
  const int dim = coarse_.dimension();
  if (coarse_.state().mean_basis == MeanBasis::kExplicit)
    throw InputError("co-kriging: the coarse GP's mean basis must be built in, not explicit");
  if (difference_basis_ == MeanBasis::kExplicit)
    throw InputError("co-kriging: difference_basis must be zero, constant or linear");
  (void)mean_basis_name(difference_basis_);
  if (difference_.state().mean_basis != MeanBasis::kExplicit)
    throw InputError("co-kriging: the difference GP's mean basis must be the explicit F(x)");
  if (difference_.dimension() != dim)
    throw InputError("co-kriging: the coarse GP has " + std::to_string(dim) +
                     " inputs, the difference GP " + std::to_string(difference_.dimension()));
  scale_terms_ = scale_terms(form_, dim);
  const int expected = scale_terms_ + rom::basis_size(difference_basis_, dim);
  if (difference_.basis_size() != expected)
    throw InputError(
        "co-kriging: the difference GP's basis has " + std::to_string(difference_.basis_size()) +
        " terms; a " + scale_factor_name(form_) + " scale factor and a " +
        mean_basis_name(difference_basis_) + " difference basis make " + std::to_string(expected));
}

double CoKriging::scale_factor(const Eigen::VectorXd& x) const {
  if (x.size() != coarse_.dimension())
    throw InputError("co-kriging: x has " + std::to_string(x.size()) + " inputs, the model " +
                     std::to_string(coarse_.dimension()));
  const Eigen::VectorXd g = basis_rows(scale_basis(form_), x.transpose()).transpose();
  return g.dot(difference_.state().beta.head(scale_terms_));
}

Prediction CoKriging::predict(const Eigen::VectorXd& x) const {
  const Prediction c = coarse_.predict(x);
  const Eigen::VectorXd f =
      fine_basis(form_, difference_basis_, x.transpose(), Eigen::VectorXd::Constant(1, c.mean))
          .transpose();
  const Prediction d = difference_.predict(x, f);
  const double rho = scale_factor(x);
  Prediction out;
  out.mean = d.mean;
  out.latent_variance = rho * rho * c.latent_variance + d.latent_variance;
  out.observation_variance =
      out.latent_variance + difference_.state().hyperparameters.nugget_variance;
  return out;
}

BatchPrediction CoKriging::predict_batch(const Eigen::MatrixXd& x) const {
  const BatchPrediction c = coarse_.predict_batch(x);
  const BatchPrediction d =
      difference_.predict_batch(x, fine_basis(form_, difference_basis_, x, c.mean));
  const Eigen::VectorXd rho =
      basis_rows(scale_basis(form_), x) * difference_.state().beta.head(scale_terms_);
  BatchPrediction out;
  out.mean = d.mean;
  out.latent_variance = rho.cwiseAbs2().cwiseProduct(c.latent_variance) + d.latent_variance;
  out.observation_variance =
      (out.latent_variance.array() + difference_.state().hyperparameters.nugget_variance).matrix();
  return out;
}

PredictionGradient CoKriging::predict_gradient(const Eigen::VectorXd& x) const {
  const int dim = coarse_.dimension();
  const PredictionGradient c = coarse_.predict_gradient(x);
  const Eigen::VectorXd g = basis_rows(scale_basis(form_), x.transpose()).transpose();
  const Eigen::MatrixXd dg = basis_jacobian(scale_basis(form_), dim);
  const Eigen::VectorXd f =
      fine_basis(form_, difference_basis_, x.transpose(), Eigen::VectorXd::Constant(1, c.mean))
          .transpose();
  // dF/dx: d(mu_c g)/dx = g (dmu_c/dx)^T + mu_c dg/dx; then delta's own terms.
  Eigen::MatrixXd df(f.size(), dim);
  df.topRows(scale_terms_) = g * c.mean_gradient.transpose() + c.mean * dg;
  df.bottomRows(f.size() - scale_terms_) = basis_jacobian(difference_basis_, dim);
  const PredictionGradient d = difference_.predict_gradient(x, f, df);
  const Eigen::VectorXd rho_coefficients = difference_.state().beta.head(scale_terms_);
  const double rho = g.dot(rho_coefficients);
  const Eigen::VectorXd drho = dg.transpose() * rho_coefficients;
  PredictionGradient out;
  out.mean = d.mean;
  out.mean_gradient = d.mean_gradient;
  // var = rho^2 s_c^2 + s_d^2: d var = 2 rho s_c^2 d rho + 2 rho^2 s_c d s_c + 2 s_d d s_d.
  const double var = rho * rho * c.latent_sd * c.latent_sd + d.latent_sd * d.latent_sd;
  const Eigen::VectorXd dvar = 2 * rho * c.latent_sd * c.latent_sd * drho +
                               2 * rho * rho * c.latent_sd * c.latent_sd_gradient +
                               2 * d.latent_sd * d.latent_sd_gradient;
  out.latent_sd = std::sqrt(var);
  out.latent_sd_gradient =
      out.latent_sd > 0 ? (dvar / (2 * out.latent_sd)).eval() : Eigen::VectorXd::Zero(dim).eval();
  return out;
}

void write_co_kriging(H5::Group& group, const CoKriging& model) {
  hdf5::write_text(group, "format", kFormat);
  hdf5::write_text(group, "scale_factor", scale_factor_name(model.scale_factor_form()));
  hdf5::write_text(group, "difference_basis", mean_basis_name(model.difference_basis()));
  H5::Group coarse = hdf5::create_subgroup(group, "coarse");
  write_gaussian_process(coarse, model.coarse());
  H5::Group difference = hdf5::create_subgroup(group, "difference");
  write_gaussian_process(difference, model.difference());
}

CoKriging read_co_kriging(const H5::Group& group, const std::string& what) {
  const std::string format = hdf5::read_text(group, "format", what);
  if (format != kFormat)
    throw InputError(what + ": attribute 'format' is '" + format + "', expected '" + kFormat +
                     "' (not a beltlab co-kriging group)");
  const ScaleFactorForm form = scale_factor_from_name(hdf5::read_text(group, "scale_factor", what),
                                                      what + ", attribute 'scale_factor'");
  const MeanBasis basis = mean_basis_from_name(hdf5::read_text(group, "difference_basis", what),
                                               what + ", attribute 'difference_basis'");
  GaussianProcess coarse =
      read_gaussian_process(hdf5::open_subgroup(group, "coarse", what), what + ", group 'coarse'");
  GaussianProcess difference = read_gaussian_process(hdf5::open_subgroup(group, "difference", what),
                                                     what + ", group 'difference'");
  try {
    return CoKriging(std::move(coarse), std::move(difference), form, basis);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

}  // namespace beltlab::rom
