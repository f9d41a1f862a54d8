// The impact scene's contact recorder against Hertz theory and the input restitution.
#include <catch2/catch.hpp>
#include <cmath>

#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

TEST_CASE("impact scene reports Hertz contact quantities for a head-on collision", "[impact]") {
  const double e = GENERATE(0.3, 0.7, 1.0);
  auto scene = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/impact.toml",
                                     {{"pairs.0.restitution", std::to_string(e)}});
  const auto r = fullmodel::run_scene(scene);
  const toml::array& contacts = *r.results["contacts"].as_array();
  const toml::table* pair = nullptr;
  for (const auto& c : contacts)
    if (c.as_table()->get("body_b")->as_string()->get() == "particle 2") pair = c.as_table();
  REQUIRE(pair);
  CHECK(pair->get("ended")->as_boolean()->get());
  // Two equal glass spheres (R = 5 mm, E = 60 GPa, nu = 0.22, 2500 kg/m3) at 1 m/s relative.
  const double E = 6e10, nu = 0.22, R = 0.005, rho = 2500, v = 1.0;
  const double m = rho * 4.0 / 3.0 * M_PI * R * R * R;
  const double Es = 1.0 / (2 * (1 - nu * nu) / E), Rs = R / 2, ms = m / 2;
  const double en = pair->get("normal_restitution")->value<double>().value();
  // The restitution damping is calibrated to e (restitution_damping.hpp); dt = t_c/300 limits
  // the discrete error to well below 1 %.
  CHECK(en == Approx(e).epsilon(0.01));
  if (e == 1.0) {
    const double dmax = std::pow(15 * ms * v * v / (16 * Es * std::sqrt(Rs)), 0.4);
    const double fmax = 4.0 / 3.0 * Es * std::sqrt(Rs) * std::pow(dmax, 1.5);
    const double tc = 2.868 * std::pow(ms * ms / (Rs * Es * Es * v), 0.2);
    // Hertz theory (elastic impact, Johnson 1985 eq. 11.24 for t_c); 1 % is the verification's
    // tolerance for the peak overlap and force, met with ~100 steps per contact.
    CHECK(pair->get("max_overlap_m")->value<double>().value() == Approx(dmax).epsilon(0.01));
    CHECK(pair->get("max_normal_force_N")->value<double>().value() == Approx(fmax).epsilon(0.01));
    // The duration's ends are interpolated between steps: counted in whole steps it could be off
    // by a step at each end (dt / tc ~ 1 % here); interpolated, what remains is the change of the
    // overlap rate over the fraction of a step at each end, where the force is near zero, and
    // velocity Verlet's O((omega dt)^2) error over the contact, both far below a tenth of a
    // step, and the rounding of eq. 11.24's constant to 2.868 (1.7e-4 relative, a twentieth of a
    // step here): a tenth of a step is the tolerance.
    const double dt = r.config->root().sub("dem").real("dt");
    INFO("contact " << pair->get("contact_duration_s")->value<double>().value() << " s, Hertz "
                    << tc << " s, dt " << dt << " s");
    CHECK(std::abs(pair->get("contact_duration_s")->value<double>().value() - tc) < 0.1 * dt);
  }
}
