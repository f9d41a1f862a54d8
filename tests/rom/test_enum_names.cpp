// The names the reduced model's enums carry in its files (beltlab-rom-1, beltlab-cokriging-1)
// and fit reports, written out here by hand: the lists are read by position, so a value added
// or moved in an enum without its name shows here.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "rom/gaussian_process.hpp"
#include "rom/kernel.hpp"
#include "rom/marginal_likelihood.hpp"
#include "rom/mean_basis.hpp"
#include "rom/multi_fidelity.hpp"

using namespace beltlab;
using namespace beltlab::rom;
using Catch::Matchers::Contains;

TEST_CASE("rom enum names: each value's name in files, and back", "[rom]") {
  CHECK(kernel_name(Kernel::kSquaredExponential) == "squared_exponential");
  CHECK(kernel_name(Kernel::kMatern52) == "matern52");
  CHECK(likelihood_name(Likelihood::kRestricted) == "restricted");
  CHECK(likelihood_name(Likelihood::kMaximum) == "maximum");
  CHECK(mean_basis_name(MeanBasis::kZero) == "zero");
  CHECK(mean_basis_name(MeanBasis::kConstant) == "constant");
  CHECK(mean_basis_name(MeanBasis::kLinear) == "linear");
  CHECK(mean_basis_name(MeanBasis::kExplicit) == "explicit");
  CHECK(scale_factor_name(ScaleFactorForm::kConstant) == "constant");
  CHECK(scale_factor_name(ScaleFactorForm::kLinear) == "linear");
  CHECK(termination_name(FitTermination::kConverged) == "converged");
  CHECK(termination_name(FitTermination::kEvaluationLimit) == "evaluation limit");
  CHECK(termination_name(FitTermination::kRoundoffLimited) == "round-off limited");
  CHECK(termination_name(FitTermination::kOptimiserFailure) == "optimiser failure");
  CHECK(kernel_from_name("matern52", "f") == Kernel::kMatern52);
  CHECK(likelihood_from_name("maximum", "f") == Likelihood::kMaximum);
  CHECK(mean_basis_from_name("explicit", "f") == MeanBasis::kExplicit);
  CHECK(scale_factor_from_name("linear", "f") == ScaleFactorForm::kLinear);
  // An unknown name or value: an InputError that names where and what is allowed.
  CHECK_THROWS_WITH(kernel_from_name("matern32", "model.h5: outputs/x/gp"),
                    Contains("model.h5: outputs/x/gp") && Contains("'matern32'") &&
                        Contains("squared_exponential") && Contains("matern52"));
  CHECK_THROWS_AS(kernel_name(static_cast<Kernel>(7)), InputError);
}
