// Builds a core component from an installed hhv and prints a number the package test checks: the
// HPA of the thesis's design point (P0 = 17 MPa, V0 = 70 L, k = 1.4) holding 10 L of oil is at
// P0 (V0 / (V0 − 10 L))^k = 21.094752 MPa.
#include <cstdio>

#include "core/accumulator.hpp"
#include "core/units.hpp"

int main() {
  const hhv::Accumulator hpa{hhv::AccumulatorParams{}};
  const double p = hpa.pressure_from_oil_volume(10.0 * hhv::units::kLitre);
  std::printf("hhv consumer: HPA with 10 L of oil at %.6f MPa\n", hhv::units::Pa_to_MPa(p));
  return 0;
}
