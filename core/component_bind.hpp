// The TOML field lists of the component parameter structs that more than one vehicle file uses
// (core/config.hpp's bind() convention): the body and tyres ([vehicle]), an HPM, the HPA and the
// LPA. A section name other than the default binds the same fields under another section (the
// IHV's [ihm] and [chm] are two HPMs); the struct's validate() still names the default section
// ("hpm.displacement_cc"), which the loader rewrites to the section read (core/ev_config.cpp).
// Like every bind() list, the lines carry no ranges where the struct's validate() holds them.
#pragma once

#include <string>

#include "core/accumulator.hpp"
#include "core/config.hpp"
#include "core/hpm.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv {

static_assert(config::field_count<VehicleParams>() == 8, "a VehicleParams field is not bound");
static_assert(config::field_count<HpmParams>() == 15, "an HpmParams field is not bound");
static_assert(config::field_count<AccumulatorParams>() == 5, "an AccumulatorParams field is not bound");
static_assert(config::field_count<LpaParams>() == 4, "an LpaParams field is not bound");

template <class V>
void bind(V& v, VehicleParams& p) {
  v.number("vehicle.mass_kg", p.mass, 1.0, config::between(500.0, 60000.0));
  v.number("vehicle.rolling_resistance", p.rolling_resistance, 1.0, config::between(0.0, 0.1));
  v.number("vehicle.frontal_area_m2", p.frontal_area, 1.0, config::between(0.5, 20.0));
  v.number("vehicle.drag_coefficient", p.drag_coefficient, 1.0, config::between(0.05, 2.0));
  v.number("vehicle.air_density_kg_per_m3", p.air_density, 1.0, config::between(0.5, 2.0));
  v.number("vehicle.wheel_radius_m", p.wheel_radius, 1.0, config::between(0.1, 1.5));
  v.number("vehicle.wheelbase_m", p.wheelbase, 1.0, config::between(1.0, 10.0));
  v.number("vehicle.wheels_inertia_kgm2", p.wheels_inertia, 1.0, config::between(0.0, 2000.0));  // a truck's: ~40
}

template <class V>
void bind(V& v, HpmParams& p, const std::string& section = "hpm") {
  const std::string s = section + ".";
  v.number(s + "displacement_cc", p.displacement, units::kCubicCm);
  v.number(s + "pressure_nominal_MPa", p.pressure_nominal, units::kMPa);
  v.number(s + "pressure_peak_MPa", p.pressure_peak, units::kMPa);
  v.number(s + "speed_max_rpm", p.speed_max, units::kRpmToRadPerS);
  v.number(s + "gear_ratio", p.gear_ratio, 1.0);
  v.number(s + "gear_efficiency", p.gear_efficiency, 1.0);
  v.flag(s + "isolate_at_zero_displacement", p.isolate_at_zero_displacement);
  v.number(s + "loss_laminar_leak_Cs", p.coeff_laminar_leak, 1.0);
  v.number(s + "loss_turbulent_leak_Cst", p.coeff_turbulent_leak, 1.0);
  v.number(s + "loss_viscous_Cv", p.coeff_viscous, 1.0);
  v.number(s + "loss_coulomb_Cf", p.coeff_coulomb, 1.0);
  v.number(s + "loss_hydrodynamic_Ch", p.coeff_hydrodynamic, 1.0);
  v.number(s + "oil_viscosity_cSt", p.oil_kinematic_viscosity, units::kCentistokes);
  v.number(s + "oil_density", p.oil_density, 1.0);
  v.number(s + "oil_bulk_modulus_GPa", p.oil_bulk_modulus, units::kGPa);
}

template <class V>
void bind(V& v, AccumulatorParams& p) {
  v.number("hpa.pressure_min_MPa", p.pressure_min, units::kMPa);
  v.number("hpa.gas_volume_L", p.gas_volume, units::kLitre);
  v.number("hpa.pressure_max_MPa", p.pressure_max, units::kMPa);
  v.number("hpa.polytropic_index", p.polytropic_index, 1.0);
  v.number("hpa.pressure_initial_MPa", p.pressure_initial, units::kMPa);
}

template <class V>
void bind(V& v, LpaParams& p) {
  std::string model = p.model == LpaModel::Polytropic ? "polytropic" : "constant";
  v.text("lpa.model", model, {"polytropic", "constant"});
  p.model = model == "polytropic" ? LpaModel::Polytropic : LpaModel::Constant;
  v.number("lpa.pressure_precharge_MPa", p.pressure_precharge, units::kMPa);
  v.number("lpa.gas_volume_L", p.gas_volume, units::kLitre);
  v.number("lpa.polytropic_index", p.polytropic_index, 1.0);
}

}  // namespace hhv
