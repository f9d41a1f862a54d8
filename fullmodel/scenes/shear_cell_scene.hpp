#pragma once
// `shear_cell`: the angle of internal friction by a DEM analogue of a ring shear tester (Schulze)
// or a Jenike cell. A layer of bulk, periodic in x and y, lies between a base and a lid of the
// bulk's own grains held rigid (as rough as the bulk); a servo holds the lid at a normal stress
// while it moves in x at constant speed, shearing the layer (simple shear). The bulk is
// pre-sheared at a normal stress to steady flow, then sheared at lower normal stresses, each
// shear preceded by a pre-shear as in the tester's procedure (ASTM D6773); the stresses on the
// lid and the base give the yield locus and its evaluation (yield_locus.hpp): the linearised
// and the effective angle of internal friction, the steady-state shear stress and the bulk
// density at pre-shear, each with a batch-means standard error.
#include "scene.hpp"

namespace beltlab::fullmodel::scenes {

class ShearCellScene : public Scene {
 public:
  std::string name() const override { return "shear_cell"; }
  std::string summary() const override;
  void declare_keys(io::SceneSchema& schema) const override;
  void declare_results(io::ResultSchema& results) const override;
  bool resumable() const override { return true; }
  void run(const io::SceneConfig& config, RunContext& context,
           io::RunRecord& record) const override;
};

}  // namespace beltlab::fullmodel::scenes
