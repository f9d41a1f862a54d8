#include "pipe_measurement.hpp"

#include "scene.hpp"

namespace beltlab::fullmodel {

PipeCoupledMeasurement::PipeCoupledMeasurement(const PipeRig& rig, const dem::DemSystem& bulk,
                                               CoupledBelt& cb, long long window_start_step,
                                               long long series_every, Checkpointer& checkpoints,
                                               io::RunRecord& rec)
    : rig_(rig),
      bulk_(bulk),
      cb_(cb),
      series_(rec.add_series(
          "coupled",
          {"time", "roll_0", "roll_1", "roll_2", "roll_3", "roll_4", "roll_5", "roll_force_sum_z",
           "bulk_force_z", "bulk_kinetic_energy", "newton_iterations"},
          {"s", "N", "N", "N", "N", "N", "N", "N", "N", "J", "-"})),
      window_(cb, *rig.contact, rig.rolls.size(), window_start_step, series_every, checkpoints) {
  // What the coupled steps carry to the next outside the solver goes into every restart file.
  checkpoints.bind("roll_sum_z", roll_sum_z_);
  checkpoints.bind("roll_sum_y", roll_sum_y_);
}

CoupledWindow::Step PipeCoupledMeasurement::after_step() {
  const CoupledWindow::Step step = window_.begin_step();
  if (step.needs_forces()) {
    const auto f = window_.roll_forces(step);
    const Vec3 total = total_roll_force(f);
    if (step.measuring) {
      roll_sum_z_.add(-total.z());
      roll_sum_y_.add(-total.y());
    }
    if (step.series_row) {
      std::vector<double> row = {cb_.belt().time()};
      for (int r = 0; r < 6; ++r) row.push_back(f[6 * rig_.measured + r].normal_N);
      row.insert(row.end(), {-total.z(), cb_.coupling().bulk_force().z(), bulk_.kinetic_energy(),
                             static_cast<double>(step.newton_iterations)});
      series_.append(row);
    }
  }
  return step;
}

void PipeCoupledMeasurement::record(const io::SceneConfig::View& root, double carried,
                                    io::RunRecord& rec) const {
  record_roll_force_windows(rig_.rolls, window_.rolls(), rec);
  std::vector<double> mid_normals;
  for (int r = 0; r < 6; ++r)
    mid_normals.push_back(window_.rolls()[6 * rig_.measured + r].normal.mean);
  record_pipe_panel(rig_, mid_normals, root, rec);
  rec.set("roll_reaction_sum_z_N", roll_sum_z_.mean, "N");
  rec.set("roll_reaction_sum_y_N", roll_sum_y_.mean, "N");
  rec.set("roll_reaction_error", (roll_sum_z_.mean - carried) / carried, "-");
}

}  // namespace beltlab::fullmodel
