#include "slice_rig.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/dem/wall.hpp"
#include "trough_rig.hpp"

namespace beltlab::fullmodel {

double SliceRig::centre_x() const {
  return 0.5 * (dynamic_cast<dem::PlaneWall&>(bulk->wall(rear_wall)).point().x() +
                dynamic_cast<dem::PlaneWall&>(bulk->wall(front_wall)).point().x());
}

double SliceRig::wall_speed(double xc) const {
  const double v = belt_speed_m_s, P = period_m;
  if (!follow_surface) return v;
  const double xr = xc - std::floor((xc - mesh->x0()) / P) * P;  // into [x0, x0 + P)
  const double xi = mesh->x0() + (xr - mesh->x0()) * mesh->length() / P;
  const Vec3 d = mesh->point(x, mesh->sample(xi, centre_eta), 1);
  const double slope = d.z() / d.x();
  return v / (1 + slope * slope);
}

void SliceRig::set_wall_speed(double u) {
  dynamic_cast<dem::PlaneWall&>(bulk->wall(rear_wall)).set_velocity(Vec3(u, 0, 0));
  dynamic_cast<dem::PlaneWall&>(bulk->wall(front_wall)).set_velocity(Vec3(u, 0, 0));
}

double SliceRig::transport_time_s() const {
  const double travel = span_end_x_m - start_x_m;
  double v_min = belt_speed_m_s;
  for (int k = 0; k <= 400; ++k)
    v_min = std::min(v_min, wall_speed(start_x_m + travel * k / 400.0));
  return 1.05 * travel / v_min;
}

SliceRig build_slice_rig(const io::SceneConfig::View& root, const StoredBelt& stored,
                         const TroughBulk& tb, const dem::MaterialTable& mt, RunContext& ctx,
                         io::RunRecord& rec) {
  const auto sl = root.sub("slice");
  const std::string belt_file = sl.string("belt_file");
  const auto sroot = stored.config->root();
  SliceRig rig;
  rig.belt_speed_m_s = sroot.sub("belt").real("speed");
  const Vec3 g = root.sub("dem").vec3("gravity");

  // The belt: the rig's mesh rebuilt from the stored inputs (trough_rig.hpp) with the stored
  // control points; a rigid triangle mesh wall at the top cover. No BeltModel, no solve.
  rig.mesh = std::make_unique<fem::BeltMesh>(trough_strip_spec(sroot));
  const fem::BeltMesh& mesh = *rig.mesh;
  if (stored.x.size() != mesh.dofs())
    throw InputError(sl.path_of("belt_file") + " = '" + belt_file + "': /fields/" + stored.field +
                     " has " + std::to_string((stored.x.size() - 1) / 3) +
                     " control points, its stored mesh " + std::to_string(mesh.control_points()));
  rig.x = stored.x;
  const Eigen::VectorXd& x = rig.x;
  const double P = rig.period_m = mesh.period(x);
  const double B = sroot.sub("belt").real("width");
  const double lT = rig.idler_spacing_m = sroot.sub("trough").real("idler_spacing");
  const int nst = static_cast<int>(sroot.sub("trough").integer("stations"));
  // The measured span ends at the station the trough scene measures (TroughRig::measured); the
  // periodic rig's stations sit at k lT once the pretension is on (unstretched_period), to
  // within the stretch about the held point (about 1 mm at 10 kN).
  const int measured = std::min(nst / 2, nst - 2);
  const double x_b = rig.span_end_x_m = measured * lT;
  const double x_a = rig.span_start_x_m = x_b - lT;

  const double dmax = tb.size_distribution().max_diameter();
  const int wm = material_id(mt, sl, "wall_material");
  if (!mt.has_pair(tb.particle_material, wm) ||
      mt.properties(tb.particle_material, wm).friction != 0.0 ||
      mt.properties(tb.particle_material, wm).rolling_friction != 0.0)
    throw InputError(sl.path_of("wall_material") + " = '" + sl.string("wall_material") +
                     "': the slice's walls are frictionless (seed 001 section 2.2); give the "
                     "pair with bulk.material friction = 0 and rolling_friction = 0 in [[pairs]]");

  const double w = rig.slice_width_m = sl.real("width");
  const double run_in = rig.run_in_m = sl.real("run_in");
  if (w < 2 * dmax)
    throw InputError(sl.path_of("width") + " = " + std::to_string(w) +
                     " m: the slice must hold two of the largest particles side by side; "
                     "allowed at least 2 x the largest bulk.diameters (" +
                     std::to_string(2 * dmax) + " m)");
  const double x0 = rig.start_x_m = x_a - run_in;
  // Images of the periodic belt carry it past its ends (coupling/surface_transfer.hpp): far
  // enough for the whole travel, less than a period.
  const double reach = std::max(-(x0 - 0.5 * w), x_b + 0.5 * w - P) + 2 * dmax;
  if (reach >= P)
    throw InputError(sl.path_of("run_in") + " = " + std::to_string(run_in) +
                     " m: the travel would leave the belt's period and its images; allowed at "
                     "most " +
                     std::to_string(P - lT - 0.5 * w - 2 * dmax) + " m");
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * sroot.sub("belt").real("thickness");
  to.period_x_m = P;
  to.image_margin_m = std::max(reach, 2 * dmax);
  rig.belt = belt_wall_at_rest(mesh, x, to);
  const double zmin = rig.belt.z_min_m, zmax = rig.belt.z_max_m;
  double zmin_start = INFINITY;  // under the slice at the start
  for (const auto& p : rig.belt.nodes)
    if (std::abs(p.x() - x0) < 0.5 * w + dmax) zmin_start = std::min(zmin_start, p.z());
  // The surface the particles meet, rebuilt: the same sampling as /fields/final/belt/nodes.
  {
    io::Field f{"slice/belt/nodes", 0, 3, {}, "m"};
    for (const auto& p : rig.belt.surface->positions(x)) {
      f.data.insert(f.data.end(), {p.x(), p.y(), p.z()});
      ++f.rows;
    }
    rec.fields.push_back(std::move(f));
  }

  const dem::SizeDistribution psd = tb.size_distribution();
  dem::DemOptions opt = read_dem_options(root);
  const double height = trough_insertion_height(tb);
  opt.periodic = {false, false, false};
  opt.domain_min = Vec3(x0 - w - 0.1, -0.5 * B - 0.2, zmin - 0.3);
  opt.domain_max =
      Vec3(x_b + w + 0.1, 0.5 * B + 0.2, std::max(zmax, zmin_start + 0.5 * dmax + height) + 0.2);
  opt.skin = skin_from(root, psd.min_diameter());
  rig.bulk = std::make_unique<dem::DemSystem>(opt, mt);
  dem::DemSystem& bulk = *rig.bulk;
  rig.belt_wall = add_belt_wall(bulk, rig.belt, tb.belt_material);
  // Seed 001 section 2.2: the slice is limited by frictionless walls towards -x and +x that
  // move with it.
  auto rear = std::make_unique<dem::PlaneWall>(Vec3(x0 - 0.5 * w, 0, 0), Vec3(1, 0, 0));
  auto front = std::make_unique<dem::PlaneWall>(Vec3(x0 + 0.5 * w, 0, 0), Vec3(-1, 0, 0));
  rear->set_material(wm);
  front->set_material(wm);
  rear->set_name("rear");
  front->set_name("front");
  rig.rear_wall = bulk.add_wall(std::move(rear));
  rig.front_wall = bulk.add_wall(std::move(front));
  insert_trough_bulk(bulk, tb, w, x0 - 0.5 * w, x0 + 0.5 * w, zmin_start, ctx.rng(), rec);
  const double mass = rig.mass_kg = bulk.particles().total_mass();
  rec.set("bulk_weight_N", mass * g.norm(), "N");
  rec.set("bulk_weight_N_per_m", mass * g.norm() / w, "N/m");
  choose_time_step(root, bulk, rec);

  rec.set("belt_file", belt_file);
  rec.set("belt_scene", stored.record.scene);
  rec.set("belt_field", "/fields/" + stored.field);
  rec.set("belt_speed_m_s", rig.belt_speed_m_s, "m/s");
  rec.set("pretension_N", sroot.sub("trough").real("pretension"), "N");
  rec.set("idler_spacing_m", lT, "m");
  rec.set("slice_width_m", w, "m");
  rec.set("span_start_x_m", x_a, "m");
  rec.set("span_end_x_m", x_b, "m");
  rec.set("belt_mesh_nodes", static_cast<long long>(rig.belt.nodes.size()));
  rec.set("belt_mesh_triangles", static_cast<long long>(rig.belt.transfer->triangles().size()));

  rig.follow_surface = sl.string("wall_speed") == "belt_surface";
  rig.centre_eta = mesh.knot_lines_y().front() + 0.5 * mesh.width();
  return rig;
}

}  // namespace beltlab::fullmodel
