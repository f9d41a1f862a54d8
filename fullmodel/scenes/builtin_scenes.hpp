#pragma once
// The built-in scenes, one SceneDefinition each, defined in its scene file (<name>_scene.cpp);
// scene_registry.cpp lists them. A new scene declares its entry here.
#include "scene.hpp"

namespace beltlab::fullmodel::scenes {

// --- DEM scenes

// `impact`: explicit particles (position, velocity, angular velocity, radius, material) and
// optional walls; every binary contact is recorded from first touch to separation: maximum
// overlap and normal force, contact duration, normal and tangential restitution, rebound
// velocity and angular velocity. The verification scene of the contact law.
SceneDefinition impact_scene();

// `packing`: a box filled with polydisperse spheres and settled under gravity; the performance
// scene (and the settled bed of the LIGGGHTS benchmark).
SceneDefinition packing_scene();

// `repose`: angle of repose by the lifting-cylinder test. A tube standing on the floor is filled
// with particles, which settle; the tube is lifted slowly, the bulk flows out into a heap that
// settles; the angle is fitted to the heap surface profile (repose_fit.hpp).
SceneDefinition repose_scene();

// `wall_friction`: effective wall friction angle of a bulk on a plate of belt material, after the
// Jenike wall-friction test. A layer of particles, periodic in x and y, rests on the plate (z = 0)
// under a lid that a servo holds at a given normal stress; the lid is the layer's own top grains
// held rigid and fixed in x; the plate's surface moves in x at constant speed, so that the bulk
// slides over it. The effective wall friction angle is atan(mean shear force / mean normal force)
// on the plate over the steady part of the shear phase, with a batch-means standard error.
SceneDefinition wall_friction_scene();

// `shear_cell`: the angle of internal friction by a DEM analogue of a ring shear tester (Schulze)
// or a Jenike cell. A layer of bulk, periodic in x and y, lies between a base and a lid of the
// bulk's own grains held rigid (as rough as the bulk); a servo holds the lid at a normal stress
// while it moves in x at constant speed, shearing the layer (simple shear). The bulk is
// pre-sheared at a normal stress to steady flow, then sheared at lower normal stresses, each
// shear preceded by a pre-shear as in the tester's procedure (ASTM D6773); the stresses on the
// lid and the base give the yield locus and its evaluation (yield_locus.hpp): the linearised
// and the effective angle of internal friction, the steady-state shear stress and the bulk
// density at pre-shear, each with a batch-means standard error.
SceneDefinition shear_cell_scene();

// --- Belt (FEM) scenes

// `belt_span`: a straight pretensioned belt over flat idler rolls under its weight and a uniform
// load (the DIN 22101 sag case); sag against z = q lT^2 / (8 F).
SceneDefinition belt_span_scene();

// `trough_empty`: Hettler's rig without bulk (seed 001 fig. 2, steps a-d): a fabric belt laid in
// the troughing geometry over three 3-roll stations, its weight applied with the roll contacts,
// then pretensioned. Roll forces per station and roll, load ratio, sag.
SceneDefinition trough_empty_scene();

// `pipe_empty`: a pipe formed from a flat belt and held by hexagonal 6-roll panels, without bulk:
// ZG (zero gravity) and VF0 (belt weight). Roll forces by roll against the pipe rotation angle
// (the position of the belt overlap).
SceneDefinition pipe_empty_scene();

// --- Coupled scenes

// `trough`: the full seed 001 sequence (fig. 2 a-f) on Hettler's rig: the belt formed and
// pretensioned (trough_rig.hpp), loaded with bulk (DEM particles inserted above the trough and
// settled on the coupled belt) and run at belt speed v; stationary averages over a window.
// Per-roll normal and bearing forces (mean, std), load ratio, sag, the bulk flexure resistance
// from the contact forces and from the dissipated power, force and energy balances.
SceneDefinition trough_scene();

// `pipe`: the pipe conveyor section of seed 000 in its four load cases. ZG (zero gravity) and
// VF0 (belt weight) are belt-only runs (no DEM is built, as pipe_empty); VF40 and VF80 fill the
// formed pipe with bulk to that volume fraction of its inner cross section, settle it and couple
// it to the belt; per-roll forces (mean and std over a window) against the pipe rotation angle.
SceneDefinition pipe_scene();

// --- Coupled-study DEM scenes: DEM over a belt shape stored by a coupled run (no FEM)

// `slice`: seed 001 section 2.2-2.3 (figs. 4-8): a 50 mm slice of bulk (5 ... 20 mm particles)
// between two frictionless walls normal to x that move with it, carried at belt speed over the
// stationary deflected belt of a `trough` run (or the static shape of a `trough_empty` run) from
// one idler station to the next. The belt is a rigid triangle mesh wall rebuilt from the stored
// control points; no FEM is built or solved. Records the summed x contact force of the
// particles on the belt, Fx, against t_norm = position / lT, its peak and the peak's position,
// its mean over the span and the bulk flexure resistance per idler spacing that mean implies.
SceneDefinition slice_scene();

}  // namespace beltlab::fullmodel::scenes
