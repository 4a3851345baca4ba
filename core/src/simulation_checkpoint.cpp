// Saving and restoring the complete state of a Simulation (checkpoints, SPEC.md section 7).
#include <cstdint>
#include <type_traits>

#include "hydrofrac/core/io/checkpoint.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace hf {

namespace {

template <class T, class A>
void restore_array(const io::CheckpointReader& r, const std::string& name,
                   std::vector<T, A>& into) {
  const std::vector<T> v = r.array<T>(name);
  if (v.size() != into.size())
    throw SimulationError("checkpoint: '" + name + "' has " + std::to_string(v.size()) +
                          " entries, this scene needs " + std::to_string(into.size()));
  into.assign(v.begin(), v.end());
}

}  // namespace

void Simulation::save(io::CheckpointWriter& w) const {
  const auto& p = lattice_.particles;
  const auto& b = lattice_.bonds;
  w.scalar("sim/step", static_cast<std::int64_t>(step_));
  w.scalar("sim/time", time_);
  w.scalar("sim/settled", static_cast<std::int64_t>(settled_));
  w.scalar("sim/broken_total", static_cast<std::int64_t>(broken_total_));
  w.scalar("sim/last_step_events", static_cast<std::int64_t>(last_step_events_));
  for (auto [name, v] : {std::pair{"x", &p.x}, {"y", &p.y}, {"x_prev", &p.x_prev},
                         {"y_prev", &p.y_prev}, {"radius", &p.radius},
                         {"fluid_radius", &p.fluid_radius}, {"fext_x", &p.fext_x},
                         {"fext_y", &p.fext_y}})
    w.array(std::string("particles/") + name, *v);
  w.array("particles/flags", p.flags);
  w.array("bonds/rest", b.rest);
  w.array("bonds/k", b.k);
  w.array("bonds/strength", b.strength);
  w.array("bonds/broken", b.broken);

  const MechanicsState ms = mechanics_->state();
  std::vector<double> wall_position, wall_velocity, wall_stress;
  std::vector<std::uint8_t> wall_active, wall_servo;
  for (const WallSpec& ws : ms.walls) {
    wall_position.push_back(ws.position), wall_velocity.push_back(ws.velocity);
    wall_stress.push_back(ws.stress);
    wall_active.push_back(ws.active), wall_servo.push_back(ws.servo);
  }
  w.array("mechanics/wall_position", wall_position);
  w.array("mechanics/wall_velocity", wall_velocity);
  w.array("mechanics/wall_stress", wall_stress);
  w.array("mechanics/wall_active", wall_active);
  w.array("mechanics/wall_servo", wall_servo);
  w.scalar("mechanics/pure_shear", static_cast<std::int64_t>(ms.pure_shear));
  w.scalar("mechanics/time", ms.time);
  w.scalar("mechanics/box_area", ms.box_area);
  w.text("mechanics/rng", ms.rng);

  if (grid_) {
    const auto& g = *grid_;
    for (auto [name, v] : {std::pair{"P", &g.P}, {"porosity", &g.porosity},
                           {"permeability", &g.permeability},
                           {"solid_fraction", &g.solid_fraction}, {"vsx", &g.vsx},
                           {"vsy", &g.vsy}, {"number_density", &g.number_density}})
      w.array(std::string("grid/") + name, *v);
    w.scalar("grid/startup_left", static_cast<std::int64_t>(solver_->startup_remaining()));
    w.array("grid/prev_porosity", prev_porosity_);
    w.array("grid/prev_permeability", prev_permeability_);
  }

  std::vector<std::int32_t> ev_step, ev_bond, ev_round;
  std::vector<double> ev_x, ev_y, ev_angle, ev_ratio, ev_time;
  for (const Event& e : events_) {
    ev_step.push_back(e.event.step), ev_bond.push_back(e.event.bond);
    ev_round.push_back(e.event.round);
    ev_x.push_back(e.event.x), ev_y.push_back(e.event.y);
    ev_angle.push_back(e.event.angle), ev_ratio.push_back(e.event.ratio);
    ev_time.push_back(e.time);
  }
  w.array("events/step", ev_step);
  w.array("events/bond", ev_bond);
  w.array("events/round", ev_round);
  w.array("events/x", ev_x);
  w.array("events/y", ev_y);
  w.array("events/angle", ev_angle);
  w.array("events/ratio", ev_ratio);
  w.array("events/time", ev_time);
  w.array("events/breaks_per_step", breaks_per_step_);
}

void Simulation::restore(const io::CheckpointReader& r) {
  auto& p = lattice_.particles;
  auto& b = lattice_.bonds;
  step_ = r.scalar_int("sim/step");
  time_ = r.scalar_double("sim/time");
  settled_ = r.scalar_int("sim/settled") != 0;
  broken_total_ = static_cast<index_t>(r.scalar_int("sim/broken_total"));
  last_step_events_ = static_cast<std::size_t>(r.scalar_int("sim/last_step_events"));
  for (auto [name, v] : {std::pair{"x", &p.x}, {"y", &p.y}, {"x_prev", &p.x_prev},
                         {"y_prev", &p.y_prev}, {"radius", &p.radius},
                         {"fluid_radius", &p.fluid_radius}, {"fext_x", &p.fext_x},
                         {"fext_y", &p.fext_y}})
    restore_array(r, std::string("particles/") + name, *v);
  restore_array(r, "particles/flags", p.flags);
  restore_array(r, "bonds/rest", b.rest);
  restore_array(r, "bonds/k", b.k);
  restore_array(r, "bonds/strength", b.strength);
  restore_array(r, "bonds/broken", b.broken);

  MechanicsState ms;
  auto four = [&](const char* name, auto member) {
    using T = std::remove_reference_t<decltype(ms.walls[0].*member)>;
    using Stored = std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, double>;
    const auto v = r.array<Stored>(name);
    if (v.size() != 4) throw SimulationError(std::string("checkpoint: bad ") + name);
    for (int k = 0; k < 4; ++k) ms.walls[k].*member = static_cast<T>(v[k]);
  };
  four("mechanics/wall_position", &WallSpec::position);
  four("mechanics/wall_velocity", &WallSpec::velocity);
  four("mechanics/wall_stress", &WallSpec::stress);
  four("mechanics/wall_active", &WallSpec::active);
  four("mechanics/wall_servo", &WallSpec::servo);
  ms.pure_shear = r.scalar_int("mechanics/pure_shear") != 0;
  ms.time = r.scalar_double("mechanics/time");
  ms.box_area = r.scalar_double("mechanics/box_area");
  ms.rng = r.text("mechanics/rng");
  mechanics_->set_state(ms);

  if (grid_) {
    auto& g = *grid_;
    for (auto [name, v] : {std::pair{"P", &g.P}, {"porosity", &g.porosity},
                           {"permeability", &g.permeability},
                           {"solid_fraction", &g.solid_fraction}, {"vsx", &g.vsx},
                           {"vsy", &g.vsy}, {"number_density", &g.number_density}})
      restore_array(r, std::string("grid/") + name, *v);
    solver_->set_startup_remaining(static_cast<int>(r.scalar_int("grid/startup_left")));
    for (auto [name, v] : {std::pair{"grid/prev_porosity", &prev_porosity_},
                           {"grid/prev_permeability", &prev_permeability_}}) {
      const auto in = r.array<double>(name);
      v->assign(in.begin(), in.end());
    }
  }

  const auto ev_step = r.array<std::int32_t>("events/step");
  const auto ev_bond = r.array<std::int32_t>("events/bond");
  const auto ev_round = r.array<std::int32_t>("events/round");
  const auto ev_x = r.array<double>("events/x"), ev_y = r.array<double>("events/y");
  const auto ev_angle = r.array<double>("events/angle");
  const auto ev_ratio = r.array<double>("events/ratio");
  const auto ev_time = r.array<double>("events/time");
  events_.clear();
  for (std::size_t k = 0; k < ev_step.size(); ++k)
    events_.push_back({BreakEvent{ev_step[k], ev_bond[k], ev_x[k], ev_y[k], ev_angle[k],
                                  ev_ratio[k], ev_round[k]},
                       ev_time[k]});
  breaks_per_step_ = r.array<index_t>("events/breaks_per_step");
}

}  // namespace hf
