#include "wheelset/io/case_file.hpp"

#include <fmt/format.h>

#include <deque>
#include <future>
#include <mutex>

#include "wheelset/contact/creep_law.hpp"
#include "wheelset/core/error.hpp"
#include "wheelset/dynamics/elastic_model.hpp"
#include "wheelset/dynamics/table_geometry.hpp"
#include "wheelset/io/contact_table_file.hpp"
#include "wheelset/io/table_cache.hpp"
#include "wheelset/io/toml_reader.hpp"

namespace wheelset::io {
namespace {

void read_wheelset(Section& s, dynamics::Inertia& in) {
  in.mass = s.in_range("mass", "kg", 1.0, 1e5, in.mass);
  in.yaw_inertia = s.positive("yaw_inertia", "kg m^2", in.yaw_inertia);
  in.roll_inertia = s.positive("roll_inertia", "kg m^2", in.yaw_inertia);  // axisymmetric by default
  in.spin_inertia = s.positive("spin_inertia", "kg m^2", in.spin_inertia);
  s.finish();
}

void read_contact(Section& s, dynamics::ContactModel& c) {
  c.law = s.choice("law", contact::creep_law_names(), c.law);
  c.mu_tread = s.in_range("mu_tread", "-", 0.0, 2.0, c.mu_tread);
  c.mu_flange = s.in_range("mu_flange", "-", 0.0, 2.0, c.mu_tread);
  const double G = s.positive("shear_modulus", "Pa", c.elastic.G);
  const double nu = s.in_range("poisson_ratio", "-", 0.01, 0.49, c.elastic.nu);
  c.elastic = contact::Elastic::from_G_nu(G, nu);
  c.two_point = s.boolean("two_point", c.two_point);
  c.jump_impact = s.boolean("jump_impact", c.jump_impact);
  if (!c.jump_impact && c.two_point)
    s.fail("jump_impact", "false needs two_point = false (two-point contact is entered by a plastic strike)");
  c.normal = s.choice("normal", {"rigid", "elastic"}, c.normal);
  if (s.has("hop_tolerance")) c.hop_tolerance = s.non_negative("hop_tolerance", "m");  // (the rigid model's strikes)
  if (c.normal == "elastic") {
    c.restitution = s.in_range("restitution", "-", 0.0, 1.0, dynamics::kElasticRestitution);
    if (c.restitution == 0) s.fail("restitution", "= 0: the elastic contact's Hunt-Crossley damping needs e in (0, 1]");
    c.impact_velocity = s.positive("impact_velocity", "m/s", c.impact_velocity);
    c.stiffness_scale = s.positive("stiffness_scale", "-", c.stiffness_scale);
  } else {
    c.restitution = s.in_range("restitution", "-", 0.0, 1.0, c.restitution);
  }
  c.spin_moment = s.boolean("spin_moment", c.spin_moment);
  c.normal_tolerance = s.in_range("normal_tolerance", "-", 1e-15, 1e-3, c.normal_tolerance);
  c.max_iterations = static_cast<int>(s.integer_in("max_iterations", 1, 10000, c.max_iterations));
  s.finish();
}

void read_loads(Section& s, dynamics::Loads& l) {
  const std::string mode = s.choice("mode", {"cg", "wheel"}, "cg");
  l.mode = mode == "cg" ? dynamics::LoadMode::cg : dynamics::LoadMode::wheel;
  if (l.mode == dynamics::LoadMode::cg) {
    l.cg_vertical = s.non_negative("cg_vertical", "N", l.cg_vertical);
  } else {
    l.cg_vertical = 0;
    l.wheel_left = s.non_negative("wheel_left", "N");
    l.wheel_right = s.non_negative("wheel_right", "N", l.wheel_left);
    l.journal_half_spacing = s.positive("journal_half_spacing", "m", l.journal_half_spacing);
  }
  l.lateral_force = s.number("lateral_force", "N", l.lateral_force);
  l.lateral_force_rate = s.number("lateral_force_rate", "N/s", l.lateral_force_rate);
  l.lateral_force_rise_time = s.non_negative("lateral_force_rise_time", "s", l.lateral_force_rise_time);
  l.yaw_moment = s.number("yaw_moment", "N m", l.yaw_moment);
  l.hold_yaw = s.boolean("hold_yaw", l.hold_yaw);
  s.finish();
}

void read_suspension(Section& s, dynamics::Suspension& p) {
  p.enabled = s.boolean("enabled", true);
  p.longitudinal_stiffness = s.non_negative("longitudinal_stiffness", "N/m", 0.0);
  p.longitudinal_damping = s.non_negative("longitudinal_damping", "N s/m", 0.0);
  p.lateral_stiffness = s.non_negative("lateral_stiffness", "N/m", 0.0);
  p.lateral_damping = s.non_negative("lateral_damping", "N s/m", 0.0);
  p.half_spacing = s.positive("half_spacing", "m", p.half_spacing);
  s.finish();
}

void read_rails(Section& s, dynamics::Rails& r) {
  r.flexible = s.boolean("flexible", false);
  if (r.flexible) {
    r.mass = s.positive("mass", "kg");
    r.stiffness = s.in_range("stiffness", "N/m", 1e4, 1e11);
    r.damping = s.non_negative("damping", "N s/m", 0.0);
  }
  s.finish();
}

IrregularityDescription read_irregularity(Section& s) {
  IrregularityDescription d;
  d.present = true;
  d.scale = s.non_negative("scale", "", 1.0);
  if (s.has("file")) {
    d.file = s.file_path("file");
  } else {
    track::SynthesisOptions& o = d.synthesis;
    o.fra_class = static_cast<int>(s.integer("fra_class"));
    if (o.fra_class < 1 || o.fra_class > 6) s.fail("fra_class", fmt::format("= {}: must be 1 to 6", o.fra_class));
    const long seed = s.integer("seed", 1);
    if (seed < 0) s.fail("seed", fmt::format("= {}: must be >= 0", seed));
    o.seed = static_cast<std::uint64_t>(seed);
    o.wavelength_min = s.positive("wavelength_min", "m", o.wavelength_min);
    o.wavelength_max = s.positive("wavelength_max", "m", o.wavelength_max);
    if (!(o.wavelength_max > o.wavelength_min))
      s.fail("wavelength_max", fmt::format("= {} m: must exceed wavelength_min ({} m)", o.wavelength_max, o.wavelength_min));
    o.length = s.positive("length", "m", o.length);
    o.use = {s.boolean("alignment", true), s.boolean("gauge", true), s.boolean("profile", true),
             s.boolean("cross_level", true)};
  }
  s.finish();
  return d;
}

track::Track read_track(Section& s) {
  const double spacing = s.positive("rail_centre_spacing", "m", 1.5);
  std::vector<track::Segment> segs;
  for (Section& g : s.tables("segment")) {
    track::Segment seg;
    seg.kind = track::segment_kind(g.choice("kind", {"tangent", "transition", "curve"}));
    seg.length = g.positive("length", "m");
    if (seg.kind != track::Segment::Kind::tangent) {
      seg.radius = g.non_negative("radius", "m", 0.0);
      const double h = g.non_negative("cant", "m", 0.0);
      if (h >= spacing) g.fail("cant", fmt::format("= {} m: must be smaller than the rail-centre spacing {} m", h, spacing));
      seg.cant = track::cant_angle(h, spacing);
    }
    g.finish();
    segs.push_back(seg);
  }
  s.finish();
  try {
    return track::Track(std::move(segs), spacing);
  } catch (const InputError& e) {
    s.fail("segment", e.what());
  }
}

// Displacements and angles get atol; velocities, rates and the spin perturbation 100 atol (per second). The states
// are the rigid model's (y, psi, beta with their rates) or the elastic model's (with z and phi), each with the rails'
// when they are flexible.
std::vector<double> state_tolerances(const dynamics::ModelConfig& m, double atol) {
  const bool elastic = m.contact.normal == "elastic", flex = m.rails.flexible;
  std::vector<int> displacements = elastic ? std::vector<int>{dynamics::eY, dynamics::eZ, dynamics::ePhi, dynamics::ePsi}
                                           : std::vector<int>{dynamics::kY, dynamics::kPsi};
  if (flex)
    for (int i : elastic ? std::vector<int>{dynamics::eRailL, dynamics::eRailR}
                         : std::vector<int>{dynamics::kRailL, dynamics::kRailR})
      displacements.push_back(i);
  const std::size_t size = elastic ? (flex ? 13 : 9) : (flex ? 9 : 5);
  std::vector<double> tol(size, 100 * atol);
  for (int i : displacements) tol[static_cast<std::size_t>(i)] = atol;
  return tol;
}

void read_simulation(Section& s, dynamics::ModelConfig& model, solve::SimulationOptions& o) {
  model.speed = s.in_range("speed", "m/s", kMinSpeed, kMaxSpeed);
  o.end_time = s.positive("end_time", "s");
  o.output_interval = s.positive("output_interval", "s", 0.002);
  // Every sample is kept for the criteria and written: the cap keeps a run within memory (docs/cases.md).
  const long max_samples = s.integer_in("max_samples", 1, 100'000'000, 1'000'000);
  if (o.end_time / o.output_interval > static_cast<double>(max_samples))
    s.fail("output_interval", fmt::format("= {} s with end_time = {} s gives {:.3g} samples, more than max_samples = {} "
                                          "(raise output_interval or max_samples, or shorten end_time)",
                                          o.output_interval, o.end_time, o.end_time / o.output_interval, max_samples));
  o.integrator.method = solve::method_from_name(
      s.choice("method", {"rkf45", "dormand-prince", "cash-karp", "verner", "sdirk", "esdirk", "auto"}, "auto"));
  o.integrator.rtol = s.positive("rtol", "-", 1e-6);
  o.integrator.atol = state_tolerances(model, s.positive("atol", "m or rad", 1e-8));
  o.integrator.max_step = s.non_negative("max_step", "s", 0.0);
  o.stop_on_wheel_lift = s.boolean("stop_on_wheel_lift", true);
  o.stop_on_climb = s.boolean("stop_on_climb", true);
  s.finish();
}

void read_initial(Section& s, solve::InitialState& i) {
  i.y = s.number("y", "m", 0.0);
  i.yd = s.number("yd", "m/s", 0.0);
  i.psi = s.number("psi", "rad", 0.0);
  i.psid = s.number("psid", "rad/s", 0.0);
  i.beta = s.number("beta", "rad/s", 0.0);
  s.finish();
}

Section required(Section& root, const char* name) {
  auto t = root.table(name);
  if (!t) root.fail(name, fmt::format("the case file needs a [{}] section", name));
  return *t;
}

}  // namespace

CaseDescription read_case_description(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  toml::table t = parse_toml_file(file);
  for (const auto& o : overrides) apply_override(t, o);
  Section root(t, "", file.string());
  CaseDescription c;
  c.file = file;
  if (auto s = root.table("case")) {
    c.title = s->string("title", "");
    s->finish();
  }
  if (auto s = root.table("wheelset")) read_wheelset(*s, c.model.inertia);
  if (auto s = root.table("contact")) read_contact(*s, c.model.contact);
  if (auto s = root.table("loads")) read_loads(*s, c.model.loads);
  if (auto s = root.table("suspension")) read_suspension(*s, c.model.suspension);
  if (auto s = root.table("rails")) read_rails(*s, c.model.rails);
  if (auto s = root.table("track")) c.track = read_track(*s);
  if (auto s = root.table("irregularity")) c.irregularity = read_irregularity(*s);
  Section g = required(root, "geometry");
  c.geometry = read_geometry_description(g);
  g.finish();
  Section sim = required(root, "simulation");
  read_simulation(sim, c.model, c.simulation);
  if (auto s = root.table("initial")) {
    read_initial(*s, c.initial);
    if (c.model.loads.hold_yaw && c.initial.psid != 0)
      s->fail("psid", fmt::format("= {} rad/s: loads.hold_yaw holds the initial yaw, so its rate must be 0",
                                  c.initial.psid));
  }
  root.finish();
  return c;
}

// Everything a geometry is built from, as text (numbers in hexadecimal floating point: exact): the table file, or
// the profiles' curves, the set-up, the clearance to solve for and the search options. Every field of
// GeometryDescription must be in it.
std::string geometry_key(const GeometryDescription& d) {
  std::string k = fmt::format("table {}\n", d.table.string());
  auto out = std::back_inserter(k);
  auto profile = [&](const profile::Profile& p) {
    fmt::format_to(out, "profile {} {:a}\n", static_cast<int>(p.kind()), p.flange_back());
    for (const profile::Piece& c : p.curve().pieces()) {
      fmt::format_to(out, "{} {:a} {:a} {:a} {:a} {:a} {:a} {}", static_cast<int>(c.type), c.t0, c.t1, c.t_ref, c.tc,
                     c.zc, c.R, c.branch);
      for (double v : c.c) fmt::format_to(out, " {:a}", v);
      if (!c.spline.empty())
        for (double x : c.spline.knots()) fmt::format_to(out, " {:a}:{:a}", x, c.spline(x));
      k += '\n';
    }
  };
  const geometry::SetupInput& s = d.setup;
  for (const auto& p : s.wheel) profile(p);
  for (const auto& p : s.rail) profile(p);
  fmt::format_to(out, "r0 {:a} {:a} spacing {:a} inclination {:a} placement {} {:a} {:a} {:a} clearance {:a}\n",
                 s.r0[0], s.r0[1], s.flange_back_spacing, s.inclination, static_cast<int>(s.placement.mode),
                 s.placement.gauge, s.placement.gauge_depth, s.placement.origin_y,
                 d.flange_clearance.value_or(std::nan("")));
  const geometry::SearchOptions& o = d.search;
  fmt::format_to(out, "search {:a} {:a} {:a} {} {:a} {:a} {:a} {:a} {} {:a}\n", o.y_min, o.y_max, o.step,
                 o.stop_at_climb_limit, o.two_point_tolerance, o.secondary_window, o.jump_separation,
                 o.flange_angle_threshold, o.yaw_terms, o.yaw_step);
  return k;
}

namespace {

// The key of the geometries built in this process: with the elastic constants, which the dynamics' geometry takes.
std::string fingerprint(const GeometryDescription& d, const contact::Elastic& e) {
  return fmt::format("elastic {:a} {:a} {:a}\n", e.G, e.nu, e.E_star) + geometry_key(d);
}

// The geometries built in this process, by fingerprint: the points of a sweep that vary no [geometry] key build
// the placed profiles and the contact table once. A geometry is immutable once built; the
// first thread to ask builds it, the others wait for it. The last 16 are kept.
struct BuiltGeometry {
  std::shared_ptr<const geometry::WheelsetTrack> profiles;
  std::shared_ptr<const dynamics::GeometrySource> geometry;
};

BuiltGeometry built_geometry(const GeometryDescription& d, const contact::Elastic& elastic) {
  auto build = [&] {
    // A table file is read; otherwise the spacing solved for the flange clearance and the table built on it come
    // from the disk cache when it has them.
    static const TableCache cache = TableCache::from_environment();
    BuiltGeometry b;
    std::shared_ptr<const geometry::ContactTable> table;
    const std::string key = d.table.empty() ? geometry_key(d) : std::string();
    std::optional<CachedGeometry> hit = d.table.empty() ? cache.load(key) : std::nullopt;
    if (!d.table.empty()) {
      table = std::make_shared<const geometry::ContactTable>(read_contact_table(d.table));
    } else if (hit) {
      geometry::SetupInput setup = d.setup;
      setup.flange_back_spacing = hit->flange_back_spacing;
      b.profiles = std::make_shared<const geometry::WheelsetTrack>(std::move(setup));
      table = std::make_shared<const geometry::ContactTable>(std::move(hit->table));
    } else {
      b.profiles = place_profiles(d);
      table = std::make_shared<const geometry::ContactTable>(geometry::build_contact_table(*b.profiles, d.search));
      cache.store(key, {b.profiles->input().flange_back_spacing, *table});
    }
    b.geometry = std::make_shared<dynamics::TableGeometry>(table, elastic);
    return b;
  };
  const std::string key = fingerprint(d, elastic);
  static std::mutex mutex;
  static std::deque<std::pair<std::string, std::shared_future<BuiltGeometry>>> cache;
  std::promise<BuiltGeometry> promise;
  std::shared_future<BuiltGeometry> future;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [k, f] : cache)
      if (k == key) future = f;
    if (!future.valid()) {
      cache.emplace_back(key, promise.get_future().share());
      if (cache.size() > 16) cache.pop_front();
    }
  }
  if (future.valid()) return future.get();  // built or being built elsewhere (its error is rethrown here)
  try {
    BuiltGeometry b = build();
    promise.set_value(b);
    return b;
  } catch (...) {
    promise.set_exception(std::current_exception());
    const std::lock_guard<std::mutex> lock(mutex);  // a failed build is not kept
    std::erase_if(cache, [&](const auto& e) { return e.first == key; });
    throw;
  }
}

}  // namespace

Case build_case(CaseDescription d) {
  d.track.set_irregularity(build_irregularity(d.irregularity));
  Case c{std::move(d.file), std::move(d.title), std::move(d.model), nullptr, nullptr, std::move(d.track),
         std::move(d.simulation), d.initial};
  const BuiltGeometry b = built_geometry(d.geometry, c.model.contact.elastic);
  c.profiles = b.profiles;
  c.geometry = b.geometry;
  if (c.model.contact.normal == "elastic" && !c.profiles)
    throw InputError(fmt::format("{}: contact.normal = \"elastic\" needs the profiles: [geometry] names a contact "
                                 "table file ({}), which holds only the rigid contact", c.file.string(),
                                 d.geometry.table.string()));
  return c;
}

Case read_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return build_case(read_case_description(file, overrides));
}

}  // namespace wheelset::io
