#include "vibration/engine_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

// Piston travel from TDC and its derivative, to first order in λ (the kinematics of eq 4.17–4.18).
double travel(const EngineExcitationParams& p, double z) {
  const double r = p.crank_radius(), lam = r / p.conrod_length, s = std::sin(z);
  return r * ((1.0 - std::cos(z)) + 0.5 * lam * s * s);
}
double travel_rate(const EngineExcitationParams& p, double z) {
  const double r = p.crank_radius(), lam = r / p.conrod_length;
  return r * std::sin(z) * (1.0 + lam * std::cos(z));
}

double clearance_volume(const EngineExcitationParams& p) { return p.swept_volume() / (p.compression_ratio - 1.0); }

double volume(const EngineExcitationParams& p, double z) {
  return clearance_volume(p) + p.piston_area() * travel(p, z);
}
double volume_rate(const EngineExcitationParams& p, double z) { return p.piston_area() * travel_rate(p, z); }

double burn_rate(const EngineExcitationParams& p, double z) {  // dx_b/dζ
  if (z <= p.combustion_start) return 0.0;
  const double y = (z - p.combustion_start) / p.combustion_duration;
  const double m = p.wiebe_m;
  return p.wiebe_a * (m + 1.0) / p.combustion_duration * std::pow(y, m) * std::exp(-p.wiebe_a * std::pow(y, m + 1.0));
}
double burned(const EngineExcitationParams& p, double z) {
  if (z <= p.combustion_start) return 0.0;
  const double y = (z - p.combustion_start) / p.combustion_duration;
  return 1.0 - std::exp(-p.wiebe_a * std::pow(y, p.wiebe_m + 1.0));
}

// Pressure over the cycle as p_motored + Q p_unit (samples from ζ = −360°).
struct PressureParts {
  std::vector<double> motored, unit;
};

PressureParts pressure_parts(const EngineExcitationParams& p) {
  const int n = p.samples_per_cycle;
  const double h = 4.0 * kPi / n;
  PressureParts out;
  out.motored.assign(static_cast<std::size_t>(n), 0.0);
  out.unit.assign(static_cast<std::size_t>(n), 0.0);
  const int ivc = n / 4, evo = 3 * n / 4;  // ζ = −180°, +180°
  for (int k = 0; k < ivc; ++k) out.motored[static_cast<std::size_t>(k)] = p.intake_pressure;
  for (int k = evo + 1; k < n; ++k) out.motored[static_cast<std::size_t>(k)] = p.exhaust_pressure;
  // dp/dζ = −γ p V'/V + (γ−1)/V · q x_b', integrated for (p0 = p_int, q = 0) and (p0 = 0, q = 1).
  auto f = [&](double z, double pr, double q) {
    const double v = volume(p, z);
    return -p.gamma * pr * volume_rate(p, z) / v + (p.gamma - 1.0) / v * q * burn_rate(p, z);
  };
  double pm = p.intake_pressure, pu = 0.0;
  out.motored[static_cast<std::size_t>(ivc)] = pm;
  for (int k = ivc; k < evo; ++k) {
    const double z = -2.0 * kPi + k * h;
    for (int part = 0; part < 2; ++part) {
      double& y = part == 0 ? pm : pu;
      const double q = part == 0 ? 0.0 : 1.0;
      const double k1 = f(z, y, q);
      const double k2 = f(z + 0.5 * h, y + 0.5 * h * k1, q);
      const double k3 = f(z + 0.5 * h, y + 0.5 * h * k2, q);
      const double k4 = f(z + h, y + h * k3, q);
      y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    out.motored[static_cast<std::size_t>(k + 1)] = pm;
    out.unit[static_cast<std::size_t>(k + 1)] = pu;
  }
  return out;
}

// Gas and inertia torque of all cylinders from one cylinder's pressure.
void fill_torques(const EngineExcitationParams& p, double speed, EngineTorque& t) {
  const int n = p.samples_per_cycle;
  const double h = 4.0 * kPi / n;
  const double a = p.piston_area(), r = p.crank_radius(), lam = r / p.conrod_length;
  std::vector<double> gas1(static_cast<std::size_t>(n)), inert1(static_cast<std::size_t>(n));
  t.crank_angle.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double z = -2.0 * kPi + k * h;
    t.crank_angle[static_cast<std::size_t>(k)] = z;
    gas1[static_cast<std::size_t>(k)] = a * t.pressure[static_cast<std::size_t>(k)] * travel_rate(p, z);  // (4.17)
    inert1[static_cast<std::size_t>(k)] =
        p.reciprocating_mass * r * r * speed * speed *
        (lam / 4.0 * std::sin(z) - 0.5 * std::sin(2.0 * z) - 0.75 * lam * std::sin(3.0 * z) -
         lam * lam / 4.0 * std::sin(4.0 * z));  // (4.18)
  }
  const int shift = n / p.cylinders;  // equal firing intervals
  t.gas_torque.assign(static_cast<std::size_t>(n), 0.0);
  t.inertia_torque.assign(static_cast<std::size_t>(n), 0.0);
  t.torque.assign(static_cast<std::size_t>(n), 0.0);
  for (int c = 0; c < p.cylinders; ++c) {
    for (int k = 0; k < n; ++k) {
      const auto src = static_cast<std::size_t>(((k - c * shift) % n + n) % n);
      t.gas_torque[static_cast<std::size_t>(k)] += gas1[src];
      t.inertia_torque[static_cast<std::size_t>(k)] += inert1[src];
    }
  }
  for (int k = 0; k < n; ++k)
    t.torque[static_cast<std::size_t>(k)] =
        t.gas_torque[static_cast<std::size_t>(k)] + t.inertia_torque[static_cast<std::size_t>(k)];
  t.peak_pressure = *std::max_element(t.pressure.begin(), t.pressure.end());
  const double vmax = volume(p, kPi);
  const double p_evo = t.pressure[static_cast<std::size_t>(3 * n / 4)];
  t.indicated_work = t.heat_per_cycle * burned(p, kPi) - (p_evo - p.intake_pressure) * vmax / (p.gamma - 1.0) +
                     (p.intake_pressure - p.exhaust_pressure) * p.swept_volume();
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

EngineExcitationParams EngineExcitationParams::from_engine(const EngineParams& e) {
  EngineExcitationParams p;
  p.cylinders = e.cylinders;
  p.bore = e.bore;
  p.stroke = e.stroke;
  p.compression_ratio = e.compression_ratio;
  p.gamma = e.cycle_gamma;
  p.intake_pressure = e.intake_pressure;
  return p;
}

double EngineExcitationParams::piston_area() const { return 0.25 * kPi * bore * bore; }
double EngineExcitationParams::swept_volume() const { return piston_area() * stroke; }

void EngineExcitationParams::validate() const {
  auto need = [](bool ok, const std::string& what) { HHV_THROW_UNLESS(ok, "engine excitation: " + what); };
  need(cylinders >= 1 && cylinders <= 16, "cylinders = " + std::to_string(cylinders) + " must be in 1..16");
  need(std::isfinite(bore) && bore > 0.0, "bore must be > 0");
  need(std::isfinite(stroke) && stroke > 0.0, "stroke must be > 0");
  need(std::isfinite(compression_ratio) && compression_ratio > 1.0, "compression ratio must be > 1");
  need(std::isfinite(gamma) && gamma > 1.0 && gamma < 1.7, "gamma must be in (1, 1.7)");
  need(std::isfinite(intake_pressure) && intake_pressure > 0.0, "intake pressure must be > 0");
  need(std::isfinite(exhaust_pressure) && exhaust_pressure > 0.0, "exhaust pressure must be > 0");
  need(std::isfinite(conrod_length) && conrod_length > 2.0 * crank_radius(), "con-rod length must be > stroke");
  need(std::isfinite(reciprocating_mass) && reciprocating_mass >= 0.0, "reciprocating mass must be >= 0");
  need(std::isfinite(wiebe_a) && wiebe_a > 0.0 && std::isfinite(wiebe_m) && wiebe_m >= 0.0, "Wiebe a > 0, m >= 0");
  need(combustion_start > -kPi && combustion_start + combustion_duration < kPi && combustion_duration > 0.0,
       "combustion must start and end between IVC (-180 deg) and EVO (+180 deg)");
  need(samples_per_cycle >= 8 * cylinders && samples_per_cycle % (4 * cylinders) == 0,
       "samples per cycle must be a multiple of 4 x cylinders");
}

std::vector<double> cylinder_pressure(const EngineExcitationParams& p, double q) {
  p.validate();
  const PressureParts parts = pressure_parts(p);
  std::vector<double> out(parts.motored.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = parts.motored[k] + q * parts.unit[k];
  return out;
}

EngineTorque engine_torque_for_heat(const EngineExcitationParams& p, double speed, double q) {
  HHV_THROW_UNLESS(std::isfinite(speed) && speed > 0.0, "engine excitation: speed must be > 0");
  HHV_THROW_UNLESS(std::isfinite(q) && q >= 0.0, "engine excitation: heat per cycle must be >= 0");
  EngineTorque t;
  t.speed = speed;
  t.heat_per_cycle = q;
  t.pressure = cylinder_pressure(p, q);
  fill_torques(p, speed, t);
  return t;
}

EngineTorque engine_torque(const EngineExcitationParams& p, const EngineModel& engine, const EngineParams& ep,
                           double speed, double load) {
  p.validate();
  const double rpm = speed * 30.0 / kPi;
  HHV_THROW_UNLESS(
      std::isfinite(speed) && speed >= engine.idle_speed() * (1.0 - 1e-9) && speed <= engine.max_speed() * (1.0 + 1e-9),
      "engine speed " + format_number(rpm, 6) + " rpm must be within the engine's idle .. max speed (" +
          format_number(engine.idle_speed() * 30.0 / kPi, 6) + " .. " +
          format_number(engine.max_speed() * 30.0 / kPi, 6) + " rpm)");
  HHV_THROW_UNLESS(std::isfinite(load) && load >= 0.0 && load <= 1.0,
                   "load " + format_number(load) + " must be in [0, 1]");
  const double brake = load * engine.max_torque(speed);
  const double friction = motored_fmep(ep, speed) * p.swept_volume() * p.cylinders / (4.0 * kPi);
  // Mean gas torque is affine in Q: T(Q) = T_motored + Q T_unit.
  const PressureParts parts = pressure_parts(p);
  EngineTorque m0, m1;
  m0.pressure = parts.motored;
  m1.pressure = parts.unit;
  fill_torques(p, speed, m0);
  fill_torques(p, speed, m1);
  const double t0 = mean(m0.gas_torque), t1 = mean(m1.gas_torque);
  HHV_ASSERT(t1 > 0.0);
  const double q = std::max(0.0, (brake + friction - t0) / t1);
  EngineTorque t = engine_torque_for_heat(p, speed, q);
  t.brake_torque = brake;
  t.friction_torque = friction;
  return t;
}

}  // namespace hhv::vibration
