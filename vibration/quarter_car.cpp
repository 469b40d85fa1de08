#include "vibration/quarter_car.hpp"

#include <toml++/toml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "core/config.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::vibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

void QuarterCarParams::validate(const std::string& source) const {
  auto positive = [&](const char* key, double v) {
    HHV_THROW_UNLESS(std::isfinite(v) && v > 0.0, source + ": " + key + " = " + format_number(v) + " must be > 0");
  };
  positive("sprung_mass_kg", sprung_mass);
  positive("unsprung_mass_kg", unsprung_mass);
  positive("suspension_stiffness_N_per_m", suspension_stiffness);
  positive("tyre_stiffness_N_per_m", tyre_stiffness);
  HHV_THROW_UNLESS(std::isfinite(suspension_damping) && suspension_damping >= 0.0,
                   source + ": suspension_damping_Ns_per_m = " + format_number(suspension_damping) + " must be >= 0");
  HHV_THROW_UNLESS(std::isfinite(tyre_damping) && tyre_damping >= 0.0,
                   source + ": tyre_damping_Ns_per_m = " + format_number(tyre_damping) + " must be >= 0");
}

QuarterCarParams parse_quarter_car(const std::string& text, const std::string& source) {
  const toml::table root = config::parse_toml(text, source);
  static const std::set<std::string> kKeys = {"name",
                                              "description",
                                              "source",
                                              "sprung_mass_kg",
                                              "unsprung_mass_kg",
                                              "suspension_stiffness_N_per_m",
                                              "suspension_damping_Ns_per_m",
                                              "tyre_stiffness_N_per_m",
                                              "tyre_damping_Ns_per_m"};
  for (const auto& [k, v] : root) {
    if (!kKeys.contains(std::string(k.str()))) {
      std::string list;
      for (const auto& a : kKeys) list += (list.empty() ? "" : ", ") + a;
      throw InputError(source + ":" + std::to_string(v.source().begin.line) + ": " + std::string(k.str()) +
                       ": unknown key (allowed: " + list + ")");
    }
  }
  auto number = [&](const char* key, bool required) {
    const toml::node* n = root.get(key);
    if (n == nullptr) {
      HHV_THROW_UNLESS(!required, source + ": " + key + ": missing (a number)");
      return 0.0;
    }
    HHV_THROW_UNLESS(n->is_number(),
                     source + ":" + std::to_string(n->source().begin.line) + ": " + key + ": must be a number");
    return *config::toml_number(*n);
  };
  auto text_of = [&](const char* key) {
    const toml::node* n = root.get(key);
    if (n == nullptr) return std::string();
    HHV_THROW_UNLESS(n->is_string(), source + ": " + key + ": must be a string");
    return n->value<std::string>().value();
  };
  QuarterCarParams q;
  q.name = text_of("name");
  if (q.name.empty()) q.name = source;
  q.description = text_of("description");
  q.sprung_mass = number("sprung_mass_kg", true);
  q.unsprung_mass = number("unsprung_mass_kg", true);
  q.suspension_stiffness = number("suspension_stiffness_N_per_m", true);
  q.suspension_damping = number("suspension_damping_Ns_per_m", true);
  q.tyre_stiffness = number("tyre_stiffness_N_per_m", true);
  q.tyre_damping = number("tyre_damping_Ns_per_m", false);
  q.validate(source);
  return q;
}

QuarterCarParams load_quarter_car(const std::string& name) {
  DataLookup lookup;
  lookup.kind = "quarter car";
  lookup.subfolders = {"quarter_cars"};
  lookup.extension = ".toml";
  const std::filesystem::path file = find_data_file(name, lookup);
  std::ifstream in(file);
  HHV_THROW_UNLESS(static_cast<bool>(in), file.string() + ": cannot open quarter-car file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_quarter_car(ss.str(), file.string());
}

QuarterCarStateSpace state_space(const QuarterCarParams& q) {
  const double ms = q.sprung_mass, mu = q.unsprung_mass, ks = q.suspension_stiffness, cs = q.suspension_damping;
  const double kt = q.tyre_stiffness, ct = q.tyre_damping;
  QuarterCarStateSpace s;
  s.A << 0, 1, 0, 0,                         //
      -ks / ms, -cs / ms, ks / ms, cs / ms,  //
      0, 0, 0, 1,                            //
      ks / mu, cs / mu, -(ks + kt) / mu, -(cs + ct) / mu;
  // With tyre damping the road velocity enters too; for the FRF it is folded into B(iω) below.
  s.B << 0, 0, 0, kt / mu;
  s.C.row(0) = s.A.row(1);
  s.C.row(1) = s.A.row(3);
  s.C.row(2) << 1, 0, -1, 0;
  s.C.row(3) << 0, 0, 1, 0;
  s.D << 0, kt / mu, 0, -1;
  return s;
}

std::array<double, 2> undamped_frequencies_Hz(const QuarterCarParams& q) {
  const double ms = q.sprung_mass, mu = q.unsprung_mass, ks = q.suspension_stiffness, kt = q.tyre_stiffness;
  const double a = ms * mu, b = ks * ms + ks * mu + kt * ms, c = ks * kt;
  const double disc = std::sqrt(b * b - 4.0 * a * c);
  // Stable roots of a x² − b x + c = 0 (x = ω²): the larger by the usual formula, the smaller by c/(a x).
  const double x2 = (b + disc) / (2.0 * a);
  const double x1 = c / (a * x2);
  return {std::sqrt(x1) / kTwoPi, std::sqrt(x2) / kTwoPi};
}

QuarterCarModes damped_modes(const QuarterCarParams& q) {
  const QuarterCarStateSpace s = state_space(q);
  Eigen::EigenSolver<Eigen::Matrix4d> es(s.A, false);
  std::vector<std::complex<double>> l;
  for (int k = 0; k < 4; ++k) {
    const std::complex<double> v = es.eigenvalues()(k);
    if (v.imag() > 1e-9 * std::abs(v)) l.push_back(v);
  }
  std::sort(l.begin(), l.end(), [](auto x, auto y) { return std::abs(x) < std::abs(y); });
  QuarterCarModes m;
  for (const auto& v : l) {
    m.natural_frequencies_Hz.push_back(std::abs(v) / kTwoPi);
    m.damping_ratios.push_back(-v.real() / std::abs(v));
  }
  return m;
}

const std::array<const char*, 4>& quarter_car_outputs() {
  static const std::array<const char*, 4> kNames = {"sprung_acceleration", "unsprung_acceleration",
                                                    "suspension_deflection", "tyre_deflection"};
  return kNames;
}

Eigen::MatrixXcd quarter_car_frf(const QuarterCarParams& q, const std::vector<double>& omega) {
  const QuarterCarStateSpace s = state_space(q);
  const Eigen::Matrix4cd A = s.A.cast<std::complex<double>>();
  const Eigen::Matrix4cd C = s.C.cast<std::complex<double>>();
  Eigen::MatrixXcd H(4, static_cast<Eigen::Index>(omega.size()));
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const std::complex<double> iw(0.0, omega[k]);
    // Road input x_g e^{iωt}: the tyre force k_t x_g + c_t ẋ_g acts on the unsprung mass.
    Eigen::Vector4cd B = s.B.cast<std::complex<double>>();
    B(3) += iw * q.tyre_damping / q.unsprung_mass;
    Eigen::Vector4cd D = s.D.cast<std::complex<double>>();
    D(1) += iw * q.tyre_damping / q.unsprung_mass;
    const Eigen::Vector4cd x = (iw * Eigen::Matrix4cd::Identity() - A).fullPivLu().solve(B);
    H.col(static_cast<Eigen::Index>(k)) = C * x + D;
  }
  return H;
}

}  // namespace hhv::vibration
