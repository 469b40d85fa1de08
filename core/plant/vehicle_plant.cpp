// VehiclePlant: construction, the per-step physics (StepPhysics) and the shared step tables.
#include "core/plant/vehicle_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/vehicle.hpp"

namespace hhv::plant {

struct VehiclePlant::StepTable {
  VehicleConfig vehicle;  // without its name and accumulators (what the physics does not depend on)
  bool cap_demand = false;
  BrakingConstraint braking = BrakingConstraint::kIdeal;
  RegenBrakingRule braking_rule;
  EngineStopPolicy engine_stop = EngineStopPolicy::StartStop;
  std::vector<CycleStep> steps;
  std::vector<double> accel;
  std::vector<std::size_t> capped;
  std::vector<StepPhysics> physics;
};

namespace {

VehicleConfig without_accumulators(const VehicleConfig& v) {
  VehicleConfig c = v;
  c.name.clear();
  c.hpa = AccumulatorParams{};
  c.lpa = LpaParams{};
  return c;
}

// kg/J, the lowest BSFC over the map's nodes inside the operating range (T > 0).
double best_bsfc(const EngineModel& e) {
  const Table2& fuel = e.fuel_table();
  double best = kInf;
  for (double w : fuel.axis(0).points()) {
    if (w < e.idle_speed() || w > e.max_speed()) continue;
    for (double T : fuel.axis(1).points())
      if (T > 0.0 && T <= e.max_torque(w)) best = std::min(best, e.bsfc(w, T));
  }
  HHV_THROW_UNLESS(best < kInf, "engine " + e.name() + ": no fuel map node with torque > 0 in its speed range");
  return best;
}

}  // namespace

void PlantOptions::validate() const {
  braking_rule.validate();
  HHV_THROW_UNLESS(pressure_table_points >= 16,
                   "pressure_table_points = " + std::to_string(pressure_table_points) + " must be >= 16");
  if (pressure_min && pressure_max)
    HHV_THROW_UNLESS(*pressure_min < *pressure_max,
                     "pressure_min = " + format_number(*pressure_min / 1e6) +
                         " MPa must be < pressure_max = " + format_number(*pressure_max / 1e6) + " MPa");
}

HpmLinear::HpmLinear(double* b, std::size_t S)
    : flow_a_pos(b),
      flow_b_pos(b + S),
      flow_a_neg(b + 2 * S),
      flow_b_neg(b + 3 * S),
      pressure_difference(b + 4 * S),
      work(b + 5 * S) {}

VehiclePlant::VehiclePlant(const VehicleConfig& vehicle, const DriveCycle& cycle, PlantOptions options,
                           std::shared_ptr<const StepTable> table)
    : config_(vehicle),
      hydraulics_(vehicle.has_hydraulics()),
      engine_(vehicle.engine),
      hpm_(vehicle.hpm),
      hpa_(vehicle.hpa),
      lpa_(vehicle.lpa),
      braking_(braking_geometry(vehicle.braking, vehicle.vehicle.wheelbase, vehicle.vehicle.mass)),
      steps_(cycle.steps()),
      cap_demand_(options.cap_demand),
      braking_constraint_(options.braking),
      braking_rule_(options.braking_rule) {
  options.validate();
  engine_stop_ = options.engine_stop.value_or(hydraulics_ ? EngineStopPolicy::StartStop : EngineStopPolicy::Idle);
  HHV_THROW_UNLESS(!steps_.empty(), "cycle " + cycle.name() + " has no step");
  gear_count_ = config_.driveline.gear_count();
  HHV_THROW_UNLESS(gear_count_ >= 1 && gear_count_ <= kMaxGears,
                   "driveline.gear_ratios: 1 to " + std::to_string(kMaxGears) + " gears supported");
  if (hydraulics_) {
    pressure_min_ = options.pressure_min.value_or(config_.hpa.pressure_min);
    pressure_max_ = options.pressure_max.value_or(config_.hpa.pressure_max);
    HHV_THROW_UNLESS(pressure_min_ > 0 && pressure_min_ < pressure_max_,
                     "pressure_min = " + format_number(pressure_min_ / 1e6) +
                         " MPa must be > 0 and < pressure_max = " + format_number(pressure_max_ / 1e6) + " MPa");
    build_pressure_table(options.pressure_table_points);
  }
  build_fuel_torque_axis();
  sync_fuel_per_joule_ = best_bsfc(engine_);
  if (table) {
    if (!(table->vehicle == without_accumulators(vehicle)) || table->cap_demand != cap_demand_ ||
        table->braking != braking_constraint_ || !(table->braking_rule == braking_rule_) ||
        table->engine_stop != engine_stop_ || table->steps != steps_)
      throw std::invalid_argument("VehiclePlant: the step table was built for another vehicle, cycle or options");
    accel_ = table->accel;
    capped_ = table->capped;
    table_ = std::move(table);
    return;
  }
  accel_.resize(steps_.size());
  for (std::size_t k = 0; k < steps_.size(); ++k) accel_[k] = steps_[k].accel_mps2;
  if (cap_demand_) cap_accelerations();
}

VehiclePlant::~VehiclePlant() = default;

// The oil-volume table on a uniform grid 1 % wider than the pressure range on each side. Per cell j:
// P linear between the nodes, and Δp = D_j + B f + A f² through the node values D_j, D_j+1 with the
// cell's exact mean m_j (mean_pressure_difference, eq 2.16): A = 3 (D_j + D_j+1) − 6 m_j,
// B = D_j+1 − D_j − A. Its integral is exact at every node (W_j+1 = W_j + h m_j) and within 1e-12 of
// Δp between them.
void VehiclePlant::build_pressure_table(std::size_t n) {
  const double v0 = hpa_.oil_volume(pressure_min_), v1 = hpa_.oil_volume(pressure_max_);
  const double margin = 0.01 * (v1 - v0);
  table_volume_lo_ = v0 - margin;
  const double h = (v1 - v0 + 2 * margin) / static_cast<double>(n - 1);
  table_inverse_step_ = 1.0 / h;
  std::vector<double> p(n), d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = table_volume_lo_ + h * static_cast<double>(i);
    p[i] = hpa_.pressure_from_oil_volume(v);
    d[i] = p[i] - lpa_.pressure(v);
  }
  volume_cells_.resize((n - 1) * kCellDoubles);
  double work = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double m = mean_pressure_difference(hpa_, lpa_, p[j], h);
    const double a = 3.0 * (d[j] + d[j + 1]) - 6.0 * m, b = d[j + 1] - d[j] - a;
    double* cell = volume_cells_.data() + j * kCellDoubles;
    cell[0] = p[j];
    cell[1] = p[j + 1] - p[j];
    cell[2] = work;
    cell[3] = h * d[j];
    cell[4] = h * b / 2.0;
    cell[5] = h * a / 3.0;
    work += h * m;
  }
}

// Fuel rows: on the map's torque axis when uniform from 0 (the lookup is then the map's bilinear
// value), else on kMaxFuelPoints uniform points from 0 to the axis top.
void VehiclePlant::build_fuel_torque_axis() {
  const auto& ta = engine_.fuel_table().axis(1).points();
  bool uniform = ta.size() <= kMaxFuelPoints && ta.front() == 0.0;
  const double dT = (ta.back() - ta.front()) / static_cast<double>(ta.size() - 1);
  for (std::size_t j = 0; uniform && j < ta.size(); ++j)
    uniform = std::abs(ta[j] - dT * static_cast<double>(j)) <= 1e-9 * ta.back();
  if (uniform) {
    fuel_torques_ = ta;
  } else {
    fuel_torques_.resize(kMaxFuelPoints);
    for (std::size_t j = 0; j < kMaxFuelPoints; ++j)
      fuel_torques_[j] = ta.back() * static_cast<double>(j) / static_cast<double>(kMaxFuelPoints - 1);
  }
  fuel_torque_step_ = fuel_torques_[1] - fuel_torques_[0];
}

std::shared_ptr<const VehiclePlant::StepTable> VehiclePlant::step_table() const {
  if (table_) return table_;
  auto t = std::make_shared<StepTable>();
  t->vehicle = without_accumulators(config_);
  t->cap_demand = cap_demand_;
  t->braking = braking_constraint_;
  t->braking_rule = braking_rule_;
  t->engine_stop = engine_stop_;
  t->steps = steps_;
  t->accel = accel_;
  t->capped = capped_;
  t->physics.resize(steps_.size());
  for (std::size_t k = 0; k < steps_.size(); ++k) compute_step(k, t->physics[k], true);
  return t;
}

void VehiclePlant::step(std::size_t k, StepPhysics& out, bool with_fuel_rows) const {
  if (table_)
    out = table_->physics[k];
  else
    compute_step(k, out, with_fuel_rows);
}

StepPhysics VehiclePlant::step(std::size_t k) const {
  StepPhysics s;
  step(k, s);
  return s;
}

void VehiclePlant::compute_step(std::size_t k, StepPhysics& c, bool with_fuel_rows) const {
  const CycleStep& st = steps_[k];
  const VehicleParams& vp = config_.vehicle;
  const DrivelineParams& dl = config_.driveline;
  const double M = vp.mass;
  c.k = k;
  c.dt = st.dt_s;
  c.speed = st.mean_speed_mps;
  c.accel = accel_.empty() ? st.accel_mps2 : accel_[k];
  c.speed_start = c.speed - 0.5 * c.accel * c.dt;
  const double speed_end = c.speed + 0.5 * c.accel * c.dt;
  c.standstill = st.v0_mps < kStandstillSpeedMps && st.v1_mps < kStandstillSpeedMps;
  c.wheel_speed = c.speed / vp.wheel_radius;
  c.driveshaft_speed = dl.final_drive_ratio * c.speed / vp.wheel_radius;
  c.hpm_speed = hydraulics_ ? hpm_.speed_from_driveshaft(c.driveshaft_speed) : 0.0;
  c.hpm_can_engage = hydraulics_ && !c.standstill && hpm_.clutch_engaged(c.hpm_speed);
  const double hpm_ratio = c.hpm_can_engage ? config_.hpm.gear_ratio : 0.0;
  const double road_load = road_load_force(vp, M, c.speed);
  const double idle = engine_.idle_speed();
  c.idle_fuel = engine_.idle_fuel_rate() * c.dt;
  c.declutched_fuel = engine_stop_ == EngineStopPolicy::Idle ? c.idle_fuel : 0.0;
  c.envelope_force = envelope_force(c.speed);
  c.fuel_row_inverse_step = 1.0 / fuel_torque_step_;
  const Table2& fuel = engine_.fuel_table();
  for (std::size_t g = 0; g < gear_count_; ++g) {
    // the engine group's energy change over the step, at the wheels (header)
    const int gear = static_cast<int>(g) + 1;
    const double engine_group_torque =
        c.standstill ? 0.0
                     : (engine_group_energy(gear, speed_end) - engine_group_energy(gear, c.speed_start)) /
                           (c.wheel_speed * c.dt);
    for (int hpm_closed = 0; hpm_closed < 2; ++hpm_closed) {
      const double declutched =
          c.standstill ? 0.0
                       : wheel_torque_demand(vp, dl, M, g, false, hpm_closed ? hpm_ratio : 0.0, c.accel, road_load);
      c.demand[0][hpm_closed][g] = declutched;
      c.demand[1][hpm_closed][g] = declutched + engine_group_torque;
    }
    const double r = dl.gear_ratios[g] * dl.final_drive_ratio;
    const double eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
    c.wheel_to_engine_drive[g] = 1.0 / (r * eta);
    c.wheel_to_engine_overrun[g] = eta / r;
    const double we = c.driveshaft_speed * dl.gear_ratios[g];
    c.gear_allowed[g] = we <= engine_.max_speed();
    c.clutch_slips[g] = we < idle;
    c.engine_speed[g] = std::max(we, idle);
    c.engine_torque_max[g] = engine_.max_torque(c.engine_speed[g]);
    c.engine_drag[g] = c.clutch_slips[g] ? 0.0 : engine_.drag_torque(c.engine_speed[g]);
    if (with_fuel_rows)
      for (std::size_t j = 0; j < fuel_torques_.size(); ++j)
        c.fuel_row[g][j] = fuel(c.engine_speed[g], fuel_torques_[j]) * c.dt;
  }
  c.has_fuel_rows = with_fuel_rows;
  // HPM torque: T = A + B x on each side of x = 0 from x = ±1, ±½, at Δp = 0 and at the nominal
  // pressure; A and B are affine in Δp > 0.
  if (c.hpm_can_engage) {
    const double dp1 = hpm_.params().pressure_nominal;
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      double a[2], b[2];
      for (int i = 0; i < 2; ++i) {
        const double dp = i == 0 ? 0.0 : dp1;
        const double t1 = hpm_.evaluate(sx, dp, c.hpm_speed).torque_shaft;
        const double th = hpm_.evaluate(0.5 * sx, dp, c.hpm_speed).torque_shaft;
        b[i] = 2.0 * sx * (t1 - th);
        a[i] = t1 - b[i] * sx;
      }
      c.hpm_torque[side][0] = a[0];
      c.hpm_torque[side][1] = b[0];
      c.hpm_torque[side][2] = (a[1] - a[0]) / dp1;
      c.hpm_torque[side][3] = (b[1] - b[0]) / dp1;
    }
  }
  const double rh = config_.hpm.gear_ratio * dl.final_drive_ratio;
  const double eh = config_.hpm.gear_efficiency * dl.final_drive_efficiency;
  c.hpm_to_wheel_drive = rh * eh;
  c.hpm_to_wheel_overrun = rh / eh;
  // the isolated unit's drag (valve closed, clutch held: core Hpm at x = 0 with no flow)
  c.hpm_isolated_wheel_torque =
      c.hpm_can_engage ? hpm_to_wheel(hpm_.evaluate(0.0, 0.0, c.hpm_speed).torque_shaft) : 0.0;
  // the braking constraint on a braking step, from the declutched demand with the HPM clutched
  const double braking_demand = c.demand[0][1][0];
  c.regen_wheel_torque_min = -kInf;
  if (braking_constraint_ != BrakingConstraint::kIdeal && c.hpm_can_engage && braking_demand < 0.0)
    c.regen_wheel_torque_min =
        -regen_force_limit(braking_constraint_, braking_rule_, braking_, -braking_demand / vp.wheel_radius) *
        vp.wheel_radius;
}

}  // namespace hhv::plant
