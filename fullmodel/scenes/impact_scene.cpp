#include "builtin_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <type_traits>

#include "core/error.hpp"
#include "dem_scene_support.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Explicit particles and optional walls; per contact: maximum overlap and normal force, "
    "contact duration, normal and tangential restitution, rebound velocity and angular "
    "velocity (the contact-law verification scene).";

/// Follows each contact (particle pair or particle-wall) from first touch to separation.
class ContactRecorder : public dem::ContactObserver {
 public:
  struct Event {
    int i = 0, j = 0;  // j: particle index, or -(wall + 1)
    double first_time = 0, last_time = 0;
    long long steps = 0;
    // The overlaps of the first two and the last two steps in contact: where the contact began
    // and ended between steps (contact_duration).
    double first_overlap = 0, second_overlap = 0, previous_overlap = 0, last_overlap = 0;
    double max_overlap = 0, max_force = 0;
    Vec3 n = Vec3::Zero();
    double r_i = 0, r_j = 0;
    Vec3 vrel_pre = Vec3::Zero(), vc_pre = Vec3::Zero();  // relative and contact-point velocity
    Vec3 v_post_i = Vec3::Zero(), w_post_i = Vec3::Zero();
    Vec3 vrel_post = Vec3::Zero(), vc_post = Vec3::Zero();
    bool ended = false;
    long long seen_step = -1;
  };

  explicit ContactRecorder(const dem::DemSystem& s) : s_(s) {}
  /// Call before every step: velocities before the step are the pre-impact state of new contacts.
  void before_step() {
    v_prev_ = s_.particles().velocity;
    w_prev_ = s_.particles().omega;
    step_ = s_.step_count() + 1;
  }
  /// Call after every step: contacts not seen in this step have ended.
  void after_step() {
    for (auto& [key, e] : active_) {
      if (e.seen_step == step_) continue;
      const auto& p = s_.particles();
      e.ended = true;
      e.v_post_i = p.velocity[e.i];
      e.w_post_i = p.omega[e.i];
      e.vrel_post = relative_velocity(e.i, e.j, p.velocity, s_wall_velocity(e.j));
      e.vc_post = contact_point_velocity(e, p.velocity, p.omega);
      done_.push_back(e);
    }
    std::erase_if(active_, [&](const auto& kv) { return kv.second.seen_step != step_; });
  }
  void pair_contact(int i, int j, const dem::ContactInput& in,
                    const dem::ContactOutput& out) override {
    record(i, j, in, out);
  }
  void wall_contact(int i, int wall, const dem::ContactInput& in,
                    const dem::ContactOutput& out) override {
    record(i, -(wall + 1), in, out);
  }
  /// What it carries from step to step, for restart files (Checkpointer::bind_fields): the
  /// contacts under way and ended, the walls' velocities. Not the velocities before the step:
  /// before_step takes them again from the restored particles.
  template <class IO>
  void fields(IO& rw) {
    std::vector<Event> active;
    std::vector<int> walls;
    std::vector<Vec3> wall_v, wall_w;
    for (const auto& [key, e] : active_) active.push_back(e);
    for (const auto& [j, u] : wall_velocity_) {
      walls.push_back(j);
      wall_v.push_back(u);
      wall_w.push_back(wall_omega_.at(j));
    }
    event_fields(rw, active);
    event_fields(rw, done_);
    rw(walls);
    rw(wall_v);
    rw(wall_w);
    if constexpr (std::is_same_v<IO, io::BinaryReader>) {
      if (wall_v.size() != walls.size() || wall_w.size() != walls.size())
        rw.fail("wall velocities do not match the walls");
      active_.clear();
      for (const auto& e : active) active_.emplace(std::make_pair(e.i, e.j), e);
      wall_velocity_.clear();
      wall_omega_.clear();
      for (size_t k = 0; k < walls.size(); ++k) {
        wall_velocity_[walls[k]] = wall_v[k];
        wall_omega_[walls[k]] = wall_w[k];
      }
    }
  }
  std::vector<Event> events() const {
    std::vector<Event> all = done_;
    for (const auto& [k, e] : active_) all.push_back(e);
    return all;
  }

 private:
  // Every field of every event (Event holds Vec3s: not one trivially copyable value).
  template <class IO>
  static void event_fields(IO& rw, std::vector<Event>& events) {
    uint64_t n = events.size();
    rw(n);
    events.resize(n);
    for (Event& e : events) {
      rw(e.i);
      rw(e.j);
      for (auto field : {&Event::first_time, &Event::last_time, &Event::first_overlap,
                         &Event::second_overlap, &Event::previous_overlap, &Event::last_overlap,
                         &Event::max_overlap, &Event::max_force, &Event::r_i, &Event::r_j})
        rw(e.*field);
      for (auto field : {&Event::n, &Event::vrel_pre, &Event::vc_pre, &Event::v_post_i,
                         &Event::w_post_i, &Event::vrel_post, &Event::vc_post})
        rw(e.*field);
      rw(e.steps);
      rw(e.ended);
      rw(e.seen_step);
    }
  }
  Vec3 s_wall_velocity(int j) const { return j < 0 ? wall_velocity_.at(j) : Vec3::Zero(); }
  Vec3 relative_velocity(int i, int j, const std::vector<Vec3>& v, const Vec3& vw) const {
    return v[i] - (j >= 0 ? v[j] : vw);
  }
  Vec3 contact_point_velocity(const Event& e, const std::vector<Vec3>& v,
                              const std::vector<Vec3>& w) const {
    const Vec3 vr = relative_velocity(e.i, e.j, v, s_wall_velocity(e.j));
    const Vec3 wj = e.j >= 0 ? w[e.j] : wall_omega_.at(e.j);
    Vec3 vc = vr - (e.r_i * w[e.i] + e.r_j * wj).cross(e.n);
    return vc - vc.dot(e.n) * e.n;
  }
  void record(int i, int j, const dem::ContactInput& in, const dem::ContactOutput& out) {
    const auto key = std::make_pair(i, j);
    auto it = active_.find(key);
    if (it == active_.end()) {
      Event e;
      e.i = i;
      e.j = j;
      e.first_time = s_.time() + s_.options().dt;  // forces of this step act at t + dt
      e.first_overlap = in.overlap;
      e.n = in.n;
      e.r_i = in.r_i;
      e.r_j = in.r_j;
      if (j < 0) {
        // The wall's velocity at the contact point: v_rel = v_i - v_wall.
        wall_velocity_[j] = s_.particles().velocity[i] - in.v_rel;
        wall_omega_[j] = in.omega_j;
      }
      e.vrel_pre = relative_velocity(i, j, v_prev_, s_wall_velocity(j));
      e.vc_pre = contact_point_velocity(e, v_prev_, w_prev_);
      it = active_.emplace(key, e).first;
    }
    Event& e = it->second;
    e.seen_step = step_;
    e.last_time = s_.time() + s_.options().dt;
    ++e.steps;
    if (e.steps == 2) e.second_overlap = in.overlap;
    e.previous_overlap = e.last_overlap;
    e.last_overlap = in.overlap;
    e.n = in.n;
    e.max_overlap = std::max(e.max_overlap, in.overlap);
    e.max_force = std::max(e.max_force, out.normal_force);
  }

  const dem::DemSystem& s_;
  std::vector<Vec3> v_prev_, w_prev_;
  long long step_ = 0;
  std::map<std::pair<int, int>, Event> active_;
  std::vector<Event> done_;
  std::map<int, Vec3> wall_velocity_, wall_omega_;
};

/// The contact's duration, s. The overlap is sampled at the steps' force evaluations, and the
/// contact begins after the last sample without overlap and ends before the first one without:
/// counted in whole steps its duration is off by up to a step at each end. The overlap is
/// extrapolated linearly to zero from the first two samples back and from the last two forward;
/// near zero overlap the force, and so the change of the overlap rate over a step, is small
/// (Hertz: F ~ delta^1.5), so the ends are found to a small fraction of a step. A contact of one
/// step, or one under way at the end of the run, keeps the whole-step count at that end.
double contact_duration(const ContactRecorder::Event& e, double dt) {
  if (e.steps < 2) return static_cast<double>(e.steps) * dt;
  double start = e.first_time - 0.5 * dt, end = e.last_time + 0.5 * dt;
  const double rise = e.second_overlap - e.first_overlap;
  if (rise > 0) start = e.first_time - dt * std::min(1.0, e.first_overlap / rise);
  const double fall = e.previous_overlap - e.last_overlap;
  if (!e.ended)
    end = e.last_time;
  else if (fall > 0)
    end = e.last_time + dt * std::min(1.0, e.last_overlap / fall);
  return end - start;
}

toml::array vec_array(const Vec3& v) {
  return toml::array{v.x(), v.y(), v.z()};
}

void declare_results(io::ResultSchema& r) {
  r.add("contacts_recorded", "-",
        "contacts recorded (per contact: restitution, duration, ... under contacts)");
}

void declare_keys(io::SceneSchema& s) {
  declare_dem_keys(s);
  declare_wall_keys(s);
  s.describe_section("impact", "explicit particles: [[impact.particles]] blocks");
  s.add(io::real_key("impact.duration", "s", std::nullopt, 0.0, INFINITY, "simulated time", false));
  s.add(io::vec3_key("impact.particles[].position", "m", std::nullopt, "centre"));
  s.add(io::vec3_key("impact.particles[].velocity", "m/s", std::vector<double>{0, 0, 0},
                     "initial velocity"));
  s.add(io::vec3_key("impact.particles[].angular_velocity", "rad/s", std::vector<double>{0, 0, 0},
                     "initial angular velocity"));
  s.add(
      io::real_key("impact.particles[].radius", "m", std::nullopt, 0.0, INFINITY, "radius", false));
  s.add(io::string_key("impact.particles[].material", std::nullopt, {}, "material name"));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const auto particles = root.sub("impact").list("particles");
  if (particles.empty()) throw InputError("impact: no [[impact.particles]] given");
  const double duration = root.sub("impact").real("duration");
  dem::DemOptions opt = read_dem_options(root);
  dem::MaterialTable mt = read_materials(root);
  // Domain: the particles' bounding box, grown by the distance they can travel.
  Eigen::AlignedBox3d box;
  double rmin = INFINITY, reach = 0;
  for (const auto& p : particles) {
    box.extend(p.vec3("position"));
    rmin = std::min(rmin, p.real("radius"));
    reach = std::max(reach, p.vec3("velocity").norm() * duration + 10 * p.real("radius"));
  }
  opt.domain_min = box.min().array() - reach;
  opt.domain_max = box.max().array() + reach;
  opt.skin = skin_from(root, 2 * rmin);
  dem::DemSystem sys(opt, mt);
  for (const auto& p : particles) {
    const int m = material_id(sys.materials(), p, "material");
    sys.particles().add(p.vec3("position"), p.vec3("velocity"), p.vec3("angular_velocity"),
                        p.real("radius"), sys.materials().material(m).density_kg_m3, m);
  }
  add_explicit_walls(root, sys);
  choose_time_step(root, sys, rec);

  ContactRecorder recorder(sys);
  sys.set_observer(&recorder);
  ctx.checkpoints().bind_fields("contact_recorder", recorder);
  DemDriver driver(sys, ctx, rec, root, duration);
  // One phase. The recorder takes the velocities before each step: before the first at the
  // phase's start (resumed: from the restored particles), before every later one right after
  // the step before it.
  Phase impact("impact", duration);
  impact.start = [&](bool) { recorder.before_step(); };
  impact.each_step = [&] {
    recorder.after_step();
    recorder.before_step();
  };
  driver.run_phases({impact});
  sys.set_observer(nullptr);

  toml::array contacts;
  for (const auto& e : recorder.events()) {
    toml::table t;
    t.insert("body_a", "particle " + std::to_string(e.i));
    t.insert("body_b",
             e.j >= 0 ? "particle " + std::to_string(e.j) : "wall " + sys.wall(-e.j - 1).name());
    t.insert("ended", e.ended);
    t.insert("max_overlap_m", e.max_overlap);
    t.insert("max_normal_force_N", e.max_force);
    t.insert("contact_duration_s", contact_duration(e, sys.options().dt));
    const double vn_pre = e.vrel_pre.dot(e.n);
    t.insert("impact_normal_speed_m_s", -vn_pre);
    t.insert("impact_tangential_speed_m_s", e.vc_pre.norm());
    if (e.ended) {
      t.insert("normal_restitution", vn_pre != 0 ? -e.vrel_post.dot(e.n) / vn_pre : 0.0);
      // Contact-point tangential velocity after / before, signed along the incoming direction.
      const double vt = e.vc_pre.norm();
      t.insert("tangential_restitution", vt > 0 ? e.vc_post.dot(e.vc_pre) / (vt * vt) : 0.0);
      t.insert("rebound_velocity_m_s", vec_array(e.v_post_i));
      t.insert("rebound_angular_velocity_rad_s", vec_array(e.w_post_i));
    }
    contacts.push_back(std::move(t));
  }
  rec.set("contacts_recorded", static_cast<long long>(contacts.size()));
  rec.set_node("contacts", std::move(contacts),
               {{"max_overlap_m", "m"},
                {"max_normal_force_N", "N"},
                {"contact_duration_s", "s"},
                {"impact_normal_speed_m_s", "m/s"},
                {"impact_tangential_speed_m_s", "m/s"},
                {"rebound_velocity_m_s", "m/s"},
                {"rebound_angular_velocity_rad_s", "rad/s"}});
  driver.finish();
}

}  // namespace

SceneDefinition impact_scene() {
  return {"impact", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
