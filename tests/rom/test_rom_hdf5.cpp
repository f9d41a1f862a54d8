// HDF5 round trips of a GP and a co-kriging model (predictions bitwise equal afterwards) and
// the refusal of damaged and foreign groups with the dataset named.
#include <H5Cpp.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "rom/gaussian_process.hpp"
#include "rom/gaussian_process_hdf5.hpp"
#include "rom/hdf5_arrays.hpp"
#include "rom/multi_fidelity.hpp"
#include "rom_test_data.hpp"
#include "tests/cli/cli_test_support.hpp"

using namespace beltlab;
using namespace beltlab::rom;
namespace fs = std::filesystem;

namespace {

GaussianProcess small_gp() {
  auto f = [](const Eigen::VectorXd& x) { return std::exp(x[0]) * x[1] + x[2] * x[2]; };
  TrainingData d = test::sample(f, 30, 3, 0.02, 8, true);
  d.scaling.lower = Eigen::Vector3d(0.8, 5e3, 1.0);
  d.scaling.upper = Eigen::Vector3d(2.0, 30e3, 6.0);
  GaussianProcessOptions o;
  o.mean_basis = MeanBasis::kLinear;
  o.starts = 3;
  return GaussianProcess::fit(d, o);
}

// Predictions at fixed points, every output.
std::vector<double> fingerprint(const GaussianProcess& gp) {
  const Eigen::MatrixXd x = sampling::sobol_points(300, 3);
  std::vector<double> out;
  const BatchPrediction b = gp.predict_batch(x);
  for (int i = 0; i < 300; ++i) {
    out.insert(out.end(), {b.mean[i], b.latent_variance[i], b.observation_variance[i]});
    const Prediction p = gp.predict(x.row(i).transpose());
    out.insert(out.end(), {p.mean, p.latent_variance, p.observation_variance});
  }
  const PredictionGradient g = gp.predict_gradient(x.row(7).transpose());
  out.insert(out.end(), {g.mean, g.latent_sd});
  out.insert(out.end(), g.mean_gradient.data(), g.mean_gradient.data() + 3);
  out.insert(out.end(), g.latent_sd_gradient.data(), g.latent_sd_gradient.data() + 3);
  return out;
}

}  // namespace

TEST_CASE("rom hdf5: a GP read back predicts bitwise as the one written", "[rom]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_rom_test_gp_round_trip");
  const std::filesystem::path& dir = scratch_dir.path;
  const GaussianProcess gp = small_gp();
  {
    H5::H5File f((dir / "rom.h5").string(), H5F_ACC_TRUNC);
    H5::Group outputs = f.createGroup("outputs");
    H5::Group g = outputs.createGroup("idler_load");
    write_gaussian_process(g, gp);
  }
  const GaussianProcess back = [&] {
    H5::H5File f((dir / "rom.h5").string(), H5F_ACC_RDONLY);
    return read_gaussian_process(f.openGroup("/outputs/idler_load"), "rom.h5");
  }();
  CHECK(fingerprint(back) == fingerprint(gp));  // == on doubles: bitwise
  CHECK(back.state().scaling.lower == gp.state().scaling.lower);
  CHECK(back.state().scaling.upper == gp.state().scaling.upper);
  CHECK(back.state().kernel == gp.state().kernel);
  CHECK(back.state().mean_basis == MeanBasis::kLinear);
  CHECK(back.state().log_likelihood == gp.state().log_likelihood);
  // A group that already holds a GP is not written over.
  H5::H5File rw((dir / "rom.h5").string(), H5F_ACC_RDWR);
  H5::Group g = rw.openGroup("/outputs/idler_load");
  CHECK_THROWS_AS(write_gaussian_process(g, gp), OutputError);
}

TEST_CASE("rom hdf5: damaged and foreign groups give InputError naming the dataset", "[rom]") {
  const beltlab_test::ScratchDir scratch_dir("beltlab_rom_test_gp_damaged");
  const std::filesystem::path& dir = scratch_dir.path;
  const GaussianProcess gp = small_gp();
  const std::string file = (dir / "rom.h5").string();
  // Writes the GP into a fresh file, lets `damage` change it, then reads it back.
  auto read_after = [&](const std::function<void(H5::Group&)>& damage) {
    {
      H5::H5File f(file, H5F_ACC_TRUNC);
      H5::Group g = f.createGroup("gp");
      write_gaussian_process(g, gp);
      damage(g);
    }
    H5::H5File f(file, H5F_ACC_RDONLY);
    (void)read_gaussian_process(f.openGroup("gp"), "rom.h5 group 'gp'");
  };
  auto replace_vector = [](H5::Group& g, const std::string& name, const Eigen::VectorXd& v) {
    H5Ldelete(g.getId(), name.c_str(), H5P_DEFAULT);
    hdf5::write_vector(g, name, v);
  };
  const GaussianProcessState& s = gp.state();
  CHECK_THROWS_WITH(read_after([](H5::Group& g) { H5Ldelete(g.getId(), "alpha", H5P_DEFAULT); }),
                    Catch::Contains("'alpha' is missing"));
  // A changed alpha no longer solves K alpha = y - H beta.
  CHECK_THROWS_WITH(read_after([&](H5::Group& g) {
                      Eigen::VectorXd a = s.alpha;
                      a[3] *= 1.001;
                      replace_vector(g, "alpha", a);
                    }),
                    Catch::Contains("alpha"));
  // A Cholesky factor of other hyperparameters.
  CHECK_THROWS_WITH(read_after([&](H5::Group& g) {
                      Eigen::VectorXd l = s.hyperparameters.length_scales;
                      l[0] *= 1.01;
                      replace_vector(g, "length_scales", l);
                    }),
                    Catch::Contains("cholesky does not factor"));
  CHECK_THROWS_WITH(
      read_after([&](H5::Group& g) { replace_vector(g, "beta", Eigen::VectorXd::Zero(2)); }),
      Catch::Contains("beta is 2 x 1, expected 4 x 1"));
  CHECK_THROWS_WITH(read_after([&](H5::Group& g) {
                      Eigen::VectorXd y = s.y;
                      y[0] = std::numeric_limits<double>::quiet_NaN();
                      replace_vector(g, "y", y);
                    }),
                    Catch::Contains("'y' holds non-finite values"));
  CHECK_THROWS_WITH(read_after([](H5::Group& g) {
                      H5Ldelete(g.getId(), "x", H5P_DEFAULT);
                      const hsize_t dims[2] = {30, 3};
                      g.createDataSet("x", H5::PredType::NATIVE_INT, H5::DataSpace(2, dims));
                    }),
                    Catch::Contains("'x' is not floating point"));
  CHECK_THROWS_WITH(read_after([](H5::Group& g) {
                      H5Ldelete(g.getId(), "cholesky", H5P_DEFAULT);
                      hdf5::write_vector(g, "cholesky", Eigen::VectorXd::Ones(4));
                    }),
                    Catch::Contains("'cholesky' has rank 1, expected 2"));
  CHECK_THROWS_WITH(read_after([](H5::Group& g) {
                      H5Adelete(g.getId(), "kernel");
                      hdf5::write_text(g, "kernel", "matern32");
                    }),
                    Catch::Contains("kernel 'matern32' unknown"));
  // A foreign group: another format, and one without any of the GP's content.
  CHECK_THROWS_WITH(read_after([](H5::Group& g) {
                      H5Adelete(g.getId(), "format");
                      hdf5::write_text(g, "format", "beltlab-run-3");
                    }),
                    Catch::Contains("not a beltlab GP group"));
  {
    H5::H5File f(file, H5F_ACC_TRUNC);
    f.createGroup("empty");
  }
  H5::H5File f(file, H5F_ACC_RDONLY);
  CHECK_THROWS_WITH(read_gaussian_process(f.openGroup("empty"), "rom.h5 group 'empty'"),
                    Catch::Contains("rom.h5 group 'empty': attribute 'format' is missing"));
}

TEST_CASE("rom hdf5: a co-kriging model read back predicts bitwise as the one written", "[rom]") {
  TrainingData coarse, fine;
  coarse.x = Eigen::VectorXd::LinSpaced(11, 0, 1);
  coarse.y = coarse.x.col(0).unaryExpr([](double x) { return test::forrester_coarse(x); });
  fine.x = Eigen::Vector4d(0, 0.4, 0.6, 1);
  fine.y = fine.x.col(0).unaryExpr([](double x) { return test::forrester_fine(x); });
  CoKrigingOptions o;
  o.coarse.starts = o.difference.starts = 4;
  const CoKriging ck = CoKriging::fit(coarse, fine, o);
  const beltlab_test::ScratchDir scratch_dir("beltlab_rom_test_ck_round_trip");
  const std::filesystem::path& dir = scratch_dir.path;
  {
    H5::H5File f((dir / "rom.h5").string(), H5F_ACC_TRUNC);
    H5::Group g = f.createGroup("sag");
    write_co_kriging(g, ck);
  }
  const CoKriging back = [&] {
    H5::H5File f((dir / "rom.h5").string(), H5F_ACC_RDONLY);
    return read_co_kriging(f.openGroup("sag"), "rom.h5 group 'sag'");
  }();
  const Eigen::MatrixXd x = Eigen::VectorXd::LinSpaced(57, 0, 1);
  const BatchPrediction a = ck.predict_batch(x), b = back.predict_batch(x);
  CHECK(a.mean == b.mean);
  CHECK(a.latent_variance == b.latent_variance);
  for (int i = 0; i < 57; i += 7) {
    CHECK(ck.predict(x.row(i)).mean == back.predict(x.row(i)).mean);
    CHECK(ck.predict_gradient(x.row(i)).latent_sd_gradient ==
          back.predict_gradient(x.row(i)).latent_sd_gradient);
  }
  H5::H5File broken((dir / "rom.h5").string(), H5F_ACC_RDWR);
  H5Ldelete(broken.getId(), "/sag/difference/alpha", H5P_DEFAULT);
  CHECK_THROWS_WITH(read_co_kriging(broken.openGroup("sag"), "rom.h5 group 'sag'"),
                    Catch::Contains("group 'difference': dataset 'alpha' is missing"));
}
