#include "slice_transport.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "fullmodel/dem/wall.hpp"
#include "profile_peak.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

namespace {

/// The Fx peak's runner-up lies at least this far from it in t_norm (a quarter span), and a
/// margin below kPeakMarginWarning raises a warning (SliceTransport::record).
constexpr double kPeakSeparation = 0.25;
constexpr double kPeakMarginWarning = 0.25;

}  // namespace

SliceTransport::SliceTransport(const io::SceneConfig::View& root, SliceRig& rig,
                               Checkpointer& checkpoints)
    : rig_(rig) {
  const auto sl = root.sub("slice");
  z_fallen_m_ = rig.belt.z_min_m - kFallenBelowBelt_m;
  rest_speed_m_s_ = sl.real("rest_speed");
  settle_time_s_ = sl.real("settle_time");
  transport_time_s_ = rig.transport_time_s();
  bins_per_span_ = static_cast<int>(sl.integer("bins"));
  bins_run_in_ =
      static_cast<int>(std::ceil(rig.run_in_m / rig.idler_spacing_m * bins_per_span_ - 1e-9));
  bins_.resize(static_cast<size_t>(bins_run_in_ + bins_per_span_));
  gravity_x_m_s2_ = root.sub("dem").vec3("gravity").x();
  checkpoints.bind("bins", bins_);
  checkpoints.bind("transport_sums", sums_);
}

double SliceTransport::momentum_x() const {
  const auto& p = rig_.bulk->particles();
  double px = 0;
  for (size_t i = 0; i < p.size(); ++i) px += p.mass[i] * p.velocity[i].x();
  return px;
}

Phase SliceTransport::settling(io::RunRecord& rec) const {
  const dem::DemSystem& bulk = *rig_.bulk;
  const double z_fallen = z_fallen_m_, rest = rest_speed_m_s_;
  Phase settle{"settle", settle_time_s_, [&bulk, z_fallen, rest] {
                 double vmax = 0;  // of the particles on the belt
                 const auto& pp = bulk.particles();
                 for (size_t i = 0; i < pp.size(); ++i)
                   if (pp.position[i].z() >= z_fallen) vmax = std::max(vmax, pp.velocity[i].norm());
                 return bulk.time() > 0.05 && vmax < rest;
               }};
  dem::DemSystem& moving = *rig_.bulk;
  settle.each_step = [&moving, z_fallen] { park_fallen_particles(moving.particles(), z_fallen); };
  settle.end = [&rec](double elapsed) { rec.set("settle_time_s", elapsed, "s"); };
  return settle;
}

Phase SliceTransport::transport() {
  Phase transport{"transport", transport_time_s_,
                  [this] { return rig_.centre_x() >= rig_.span_end_x_m; }};
  transport.start = [this](bool resumed) {
    // Setting the speeds again is harmless (a resumed run has them in the restored walls);
    // the bulk is set moving once (a resumed run has it in the restored particles).
    dynamic_cast<dem::MeshWall&>(rig_.bulk->wall(rig_.belt_wall))
        .set_surface_velocity(Vec3(rig_.belt_speed_m_s, 0, 0));
    const double u = rig_.wall_speed(rig_.centre_x());
    rig_.set_wall_speed(u);
    if (resumed) return;
    for (auto& pv : rig_.bulk->particles().velocity) pv.x() += u;
    sums_.px0 = momentum_x();
  };
  transport.each_step = [this] { after_step(); };
  return transport;
}

void SliceTransport::after_step() {
  dem::DemSystem& bulk = *rig_.bulk;
  const int wb = rig_.belt_wall, wr = rig_.rear_wall, wf = rig_.front_wall;
  const double dt = bulk.options().dt, lT = rig_.idler_spacing_m;
  const int nb = bins_per_span_, nb_run_in = bins_run_in_;
  Sums& tally = sums_;
  park_fallen_particles(bulk.particles(), z_fallen_m_);
  ++tally.steps;
  // Fx: the x force of the particles on the belt, positive against the conveying direction
  // (seed 001 section 2.3: positive = motion resistance). Fw: the walls' x force on the bulk.
  const double fx = bulk.wall(wb).force().x(), fz = bulk.wall(wb).force().z();
  const double fw = -(bulk.wall(wr).force().x() + bulk.wall(wf).force().x());
  tally.impulse += (-fx + fw + rig_.mass_kg * gravity_x_m_s2_) * dt;
  tally.impulse_scale += (std::abs(fx) + std::abs(fw)) * dt;
  const double xc = rig_.centre_x();
  if (rig_.follow_surface) rig_.set_wall_speed(rig_.wall_speed(xc));
  const double t_norm = (xc - rig_.span_start_x_m) / lT;
  // The bulk's energy budget over the span: work of the belt (its surface motion included)
  // and of the walls on the bulk, against the change of its energy (kinetic, rotational,
  // gravity, contact elastic); the rest is dissipated.
  if (t_norm >= 1 && tally.in_span && !tally.span_done) {
    tally.span_done = true;
    tally.energy_end = bulk.energy().total();
  } else if (t_norm >= 0 && !tally.span_done) {
    if (!tally.in_span) {
      tally.in_span = true;
      tally.energy_start = bulk.energy().total();
    } else {
      tally.work_in -= (bulk.wall(wb).power() + bulk.wall(wr).power() + bulk.wall(wf).power()) * dt;
    }
  }
  const long long b = static_cast<long long>(std::floor(t_norm * nb)) + nb_run_in;
  if (b < 0 || b >= static_cast<long long>(bins_.size())) return;
  for (Bin* bin : {&bins_[static_cast<size_t>(b)], t_norm >= 0 ? &tally.span : nullptr}) {
    if (!bin) continue;
    bin->fx += fx;
    bin->fx2 += fx * fx;
    bin->fz += fz;
    bin->fw += fw;
    ++bin->n;
  }
}

void SliceTransport::record(io::RunRecord& rec) {
  dem::DemSystem& bulk = *rig_.bulk;
  Sums& tally = sums_;
  const double lT = rig_.idler_spacing_m, w = rig_.slice_width_m, x_a = rig_.span_start_x_m;
  const int nb = bins_per_span_, nb_run_in = bins_run_in_;
  const double px1 = momentum_x();
  if (!tally.span_done) tally.energy_end = bulk.energy().total();
  const double dissipated = tally.work_in - (tally.energy_end - tally.energy_start);

  // Fx against t_norm (seed 001 figs. 5-8): bin means; the peak over the span's bins.
  auto& series =
      rec.add_series("slice", {"t_norm", "x", "fx", "fx_std", "fz", "fx_walls", "samples"},
                     {"-", "m", "N", "N", "N", "N", "-"});
  std::vector<double> bin_t_norm, bin_fx;
  for (size_t k = 0; k < bins_.size(); ++k) {
    const Bin& b = bins_[k];
    if (b.n == 0) continue;
    const double t_norm = (static_cast<double>(k) - nb_run_in + 0.5) / nb;
    const double m = b.fx / b.n;
    const double sd = b.n > 1 ? std::sqrt(std::max(0.0, (b.fx2 - b.n * m * m) / (b.n - 1))) : 0.0;
    series.append(
        {t_norm, x_a + t_norm * lT, m, sd, b.fz / b.n, b.fw / b.n, static_cast<double>(b.n)});
    bin_t_norm.push_back(t_norm);
    bin_fx.push_back(m);
  }
  if (tally.span.n == 0)
    throw InputError("slice: no step fell in the measured span (dem.dt " +
                     std::to_string(bulk.options().dt) + " s against " +
                     std::to_string(transport_time_s_) + " s of transport)");
  const double fx_mean = tally.span.fx / tally.span.n;
  // The peak over the span, and the runner-up a quarter span or more from it
  // (profile_peak.hpp): seed 001's Fx has one peak at 0.87 ... 0.90 lT and is small before
  // mid-span, so its runner-up (at 0.62 lT or before) is well below it.
  // The span had steps (checked above), so a bin in t_norm 0 ... 1 holds them: a peak exists.
  const scenes::ProfilePeak peak =
      scenes::find_profile_peak(bin_t_norm, bin_fx, 0.0, 1.0, kPeakSeparation);
  rec.set("fx_peak_N", peak.value, "N");
  rec.set("fx_peak_t_norm", peak.position, "-");
  if (peak.second_index >= 0) {
    rec.set("fx_peak_second_N", peak.second_value, "N");
    rec.set("fx_peak_second_t_norm", peak.second_position, "-");
  }
  rec.set("fx_peak_margin", peak.margin, "-");
  // Below a margin of 25 % the maxima trade places with the packing: the fidelity benchmark's
  // slice over an empty belt's shallow sag gave margins 0.22, 0.18 and 0.085 for seeds 1, 2, 3
  // and its peak at 0.145, 0.175 and 0.605 lT; the test's deflected belt gives 0.82 (bench/
  // RESULTS.md "the slice's Fx peak").
  if (peak.margin < kPeakMarginWarning) {
    std::ostringstream os;
    os.precision(3);
    os << "fx_peak_t_norm = " << peak.position << " is not a stable output: Fx at t_norm "
       << peak.second_position << " (" << peak.second_value << " N) is within "
       << 100 * kPeakMarginWarning << " % of the peak (" << peak.value
       << " N); the profile has no single peak (fx_peak_margin " << peak.margin << ")";
    rec.warn(os.str());
  }
  rec.set("fx_mean_N", fx_mean, "N");
  rec.set("fz_mean_N", tally.span.fz / tally.span.n, "N");
  rec.set("fx_walls_mean_N", tally.span.fw / tally.span.n, "N");
  rec.set("t_norm_bin_width", 1.0 / nb, "-");
  // Resistance: at any instant the span holds lT / w slices at every phase of their passage, so
  // the time mean of one slice's Fx over the span times lT / w is the force the bulk exerts on
  // the belt against the conveying direction per idler spacing (seed 001 section 2.3).
  const double U = fx_mean * lT / w;
  rec.set("bulk_flexure_resistance_N", U, "N");
  rec.set("bulk_flexure_resistance_N_per_m", U / lT, "N/m");
  // The same from the energy the slice dissipates over the span, D: the span holds lT / w
  // slices, each dissipating D per passage time lT / v, so the drive supplies D lT / w per
  // lT / v, a force of D / w. Unlike Fx it is blind to a static x force the settled bed may
  // hold between the belt's friction and the walls (it does no work).
  rec.set("bulk_dissipated_J", dissipated, "J");
  rec.set("bulk_flexure_resistance_energy_N", dissipated / w, "N");
  // Bookkeeping check: the bulk's x momentum changes by the impulse of the belt, the walls and
  // gravity (velocity Verlet conserves it to the end-point terms of the trapezoidal rule).
  const double dp = px1 - tally.px0;
  rec.set("bulk_momentum_change_N_s", dp, "N s");
  rec.set("impulse_balance_error",
          std::abs(dp - tally.impulse) / std::max(1e-30, tally.impulse_scale), "-");
  long long fallen = 0;
  for (const auto& p : bulk.particles().position)
    if (p.z() < z_fallen_m_) ++fallen;
  rec.set("particles_fallen_off", fallen);
  if (fallen > 0)
    rec.warn(std::to_string(fallen) + " particles fell off the belt (below its lowest point)");
  rec.set("transport_steps", tally.steps);
}

}  // namespace beltlab::fullmodel
