#pragma once
// What the designer asks of a model of the troughed conveyor: at a design, the outputs that its
// objective and constraints need, each with its mean and 95 % interval. Two models stand behind
// the one interface:
//  - the analytic baselines (rom/output_baselines.hpp): DIN 22101 sag, Krause-Hettler's roll loads
//    at the design's load, Hettler's eq. (4) split 18 : 5 into bulk and belt flexure by DIN 22101;
//    they state no uncertainty (the interval is the value itself);
//  - the reduced model (rom::ReducedModel::predict_design): the baselines times the correction the
//    full coupled model taught it, with its 95 % intervals.
// The output names are the trough scene's results, so that a full-model run (the truth of the
// designer's model management) gives the same outputs.
#include <memory>
#include <string>
#include <vector>

#include "conveyor/conveyor_design.hpp"
#include "designer/model_management.hpp"
#include "rom/reduced_model.hpp"

namespace beltlab::designer {

/// The outputs, in the order of a ModelOutputs' vectors.
enum ConveyorOutput : std::size_t {
  kSagMax = 0,      // sag_max_m: the belt's largest sag between two stations, m
  kMiddleRollLoad,  // middle_normal_N: the centre roll's normal force, N
  kSideRollLoad,    // side_normal_N: one side roll's normal force, N
  kBulkFlexure,     // bulk_flexure_resistance_energy_N (the dissipated power over v): per idler
                    // spacing, N
  kBeltFlexure,     // belt_flexure_resistance_N: per idler spacing, N
  kConveyorOutputs
};
/// The trough scene's result names of the outputs, and their units.
const std::vector<std::string>& conveyor_output_names();
const std::vector<std::string>& conveyor_output_units();

class ConveyorModel {
 public:
  virtual ~ConveyorModel() = default;
  /// One line saying what the model is (for reports).
  virtual std::string description() const = 0;
  /// Mean and 95 % bounds of every output at the design. InputError for an invalid design.
  virtual ModelOutputs predict(const conveyor::ConveyorDesign& design) const = 0;
  /// True when the sag is the model's own (the full model's, through the ROM); false when it is
  /// DIN 22101's, so that a second sag constraint would repeat the first.
  virtual bool has_own_sag() const = 0;
  /// Where the design leaves the model's range of validity: one message per property. Properties
  /// set by the design keys in `free_keys` are left out (the optimiser's variables, which their
  /// bounds keep inside the range, or which decide the validity themselves).
  virtual std::vector<std::string> outside_validity(
      const conveyor::ConveyorDesign& design, const std::vector<std::string>& free_keys) const = 0;
};

/// The analytic baselines. Validity: DIN 22101's parabola for sag ratios up to 0.02 (seed 001).
class BaselineConveyorModel final : public ConveyorModel {
 public:
  std::string description() const override;
  ModelOutputs predict(const conveyor::ConveyorDesign& design) const override;
  bool has_own_sag() const override { return false; }
  /// The sag ratio's, unless the idler spacing or the pretension is free.
  std::vector<std::string> outside_validity(
      const conveyor::ConveyorDesign& design,
      const std::vector<std::string>& free_keys) const override;
};

/// The reduced model. A belt of another thickness than the training's base belt is seen by the
/// ROM as the same membrane stiffness and mass per width on the base thickness (rom_view): its
/// Ex and Gxy scale with t / t_base, its density with t / t_base, its bending stiffnesses stay;
/// the properties the training did not vary then differ from its base belt's, and the prediction
/// extrapolates in them (extrapolated_properties names them).
class ReducedConveyorModel final : public ConveyorModel {
 public:
  /// InputError when the model lacks an output of conveyor_output_names() (a model of a training
  /// file whose scene does not give it).
  explicit ReducedConveyorModel(rom::ReducedModel model, std::string source);
  std::string description() const override;
  ModelOutputs predict(const conveyor::ConveyorDesign& design) const override;
  bool has_own_sag() const override { return true; }
  /// The ROM variables of rom_view(design) outside the training ranges.
  std::vector<std::string> outside_validity(
      const conveyor::ConveyorDesign& design,
      const std::vector<std::string>& free_keys) const override;

  const rom::ReducedModel& reduced_model() const { return *model_; }
  /// A refitted model of the same plan replaces this one (InputError for another plan).
  void replace(rom::ReducedModel model);
  /// The training's base design (the plan template's).
  conveyor::ConveyorDesign base_design() const;
  /// The design the ROM sees (see the class comment).
  conveyor::ConveyorDesign rom_view(const conveyor::ConveyorDesign& design) const;
  /// The trough-scene inputs, other than the ROM's variables, in which rom_view(design) differs
  /// from the training's base design: "key = value (training: value)".
  std::vector<std::string> extrapolated_properties(const conveyor::ConveyorDesign& design) const;
  /// True when a full-model run of `design` is a run of the training plan (the design is the
  /// base design with the variables set), so that it may join the training set.
  bool is_training_design(const conveyor::ConveyorDesign& design) const;

 private:
  std::unique_ptr<rom::ReducedModel> model_;
  std::string source_;
  std::vector<std::size_t> columns_;  // of conveyor_output_names() in the ROM's outputs
};

/// The trough-scene design keys of `design` that differ from `reference` (relative 1e-12), but
/// those in `ignore`, and the gravity: "key = value (reference: value)".
std::vector<std::string> differing_scene_keys(const conveyor::ConveyorDesign& design,
                                              const conveyor::ConveyorDesign& reference,
                                              const std::vector<std::string>& ignore);

}  // namespace beltlab::designer
