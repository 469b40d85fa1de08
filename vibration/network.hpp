// Torsional networks: a driveline described as data, assembled into J θ̈ + C θ̇ + K θ = T
// (thesis eq 4.22–4.26; the reduced model eq 5.1–5.7).
//
// A network is a set of named inertias (nodes), shafts (spring + viscous damper, optionally across a
// gear pair) and clutches. Every node turns in its own coordinate, as in the thesis's equations:
// a shaft from node a to node b with speed ratio r = ω_a/ω_b (gear ratio, 1 for a plain shaft)
// twists by
//     δ = θ_b − θ_a / r                                                     (the K_o(θ_o − θ_i/i_g) of 4.8)
// and its stiffness k and damping c are the values seen on the b side. With g the vector with
// g_b = 1, g_a = −1/r, the shaft adds k g gᵀ to K and c g gᵀ to C, which reproduces eq (4.25)–(4.26)
// term by term (e.g. K_o/i_g² on the AMT input shaft, K_h i_h² on the main reducer).
// The special node name "ground" is a fixed frame (a shaft to it adds only to one diagonal term).
//
// A clutch (or any rigid connection) between two nodes is a kinematic constraint: engaged, the two
// nodes become one degree of freedom whose inertia is the sum (J_6 = J_6a + J_6b in Fig. 4.6);
// disengaged, they are unconnected. A rigid connection may carry a ratio (model reduction across a
// stiff geared shaft): the merged DOF is expressed in its first member's coordinate and a member m
// with θ_m = s_m θ_dof contributes J_m s_m² (reflection to a common shaft).
//
// Working modes (Table 4.1) are named sets of clutch states in the same description, the gearbox
// ratio is selected by gear number, and the vehicle body inertia can be given as mass × radius²
// (J_v = M R_w² = 7000 kg × 0.439² m = 1349 kg·m², Table 4.4), so set_vehicle_mass() changes it.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hhv::vibration {

/// A rotating inertia. J in kg·m² (TOML `inertia_kg_m2`, or `mass_kg` and `radius_m` for J = m r²).
struct Inertia {
  std::string name;
  double inertia = 0.0;          // kg·m²
  std::optional<double> mass;    // kg, when the inertia is m r² (the vehicle body)
  std::optional<double> radius;  // m
  std::string description;
};

/// A torsional spring-damper between two nodes, optionally across a gear pair.
struct Shaft {
  std::string name;
  std::string from;            // node a
  std::string to;              // node b ("ground" allowed on either end)
  double stiffness = 0.0;      // N·m/rad, seen on the `to` side
  double damping = 0.0;        // N·m·s/rad, seen on the `to` side
  double ratio = 1.0;          // r = ω_from / ω_to
  bool gearbox_ratio = false;  // ratio is the selected gear's (TOML ratio = "gearbox")
  std::string description;
};

/// A clutch: engaged = rigid connection, disengaged = no connection. reduce() also turns stiff
/// shafts into engaged "clutches" that keep the shaft's ratio.
struct Clutch {
  std::string name;
  std::string from;
  std::string to;
  bool engaged = true;
  double ratio = 1.0;  // ω_from / ω_to of the rigid connection (1 for a clutch)
  std::string description;
  bool gearbox_ratio = false;  // ratio is the selected gear's (TOML ratio = "gearbox": a synchronizer)
};

/// A driveline description. Built in code or loaded from TOML (load_network).
struct Network {
  std::string name;
  std::string description;
  std::vector<Inertia> inertias;
  std::vector<Shaft> shafts;
  std::vector<Clutch> clutches;
  std::vector<double> gear_ratios;  // AMT ratios, 1st gear first (Table 2.1)
  int gear = 1;                     // selected gear, 1-based
  std::string vehicle_node;         // node whose J = M R² follows set_vehicle_mass (optional)
  /// Working modes: mode name → (clutch name → engaged). Ordered as in the file.
  std::vector<std::pair<std::string, std::map<std::string, bool>>> modes;
  std::string mode;  // the mode applied last, empty if none
  /// Shafts treated as rigid by reduce() (TOML [reduction] rigid_shafts).
  std::vector<std::string> reduction_rigid_shafts;

  const Inertia* find_inertia(const std::string& node) const;
  Inertia* find_inertia(const std::string& node);
};

/// Checks names, references and values. @throws InputError naming `source` and the key.
void validate(const Network& network, const std::string& source = "network");

/// Sets the clutch states of a named mode. @throws InputError listing the valid modes.
void apply_mode(Network& network, const std::string& mode);
/// Selects the AMT gear (1-based). @throws InputError if out of range.
void set_gear(Network& network, int gear);
/// Sets the vehicle mass (kg) of the vehicle node (J = M R²). @throws InputError if no such node.
void set_vehicle_mass(Network& network, double mass_kg);
/// Sets one shaft's stiffness (N·m/rad), e.g. the HPM clutch for Fig. 4.17. @throws InputError.
void set_shaft_stiffness(Network& network, const std::string& shaft, double stiffness);

/// Parses a network from TOML text; `source` names the file in error messages.
/// @throws InputError "<source>: <key>: <rule>" for parse errors and bad values.
Network parse_network(const std::string& toml_text, const std::string& source);
/// Reads and parses a TOML file. @throws InputError.
Network load_network(const std::string& path);

/// Assembly options.
struct AssembleOptions {
  /// Keep only the connected part that contains this node (e.g. drop a disengaged engine, which
  /// the thesis leaves out of the HPM-driving model). Empty: keep every part.
  std::string keep_part_with;
};

/// One assembled spring-damper: twist δ = g_a θ_a + g_b θ_b (DOF coordinates), a or b = −1 for
/// ground.
struct Element {
  std::string name;
  int a = -1, b = -1;
  double ga = 0.0, gb = 0.0;
  double stiffness = 0.0, damping = 0.0;
};

/// The assembled linear system J θ̈ + C θ̇ + K θ = T.
struct System {
  std::vector<std::string> dof_names;             // "engine+clutch", "input", ...
  std::vector<std::vector<std::string>> members;  // nodes merged into each DOF
  std::vector<std::vector<double>> member_scale;  // θ_member = scale · θ_dof
  std::vector<Element> elements;                  // shafts kept in the system
  Eigen::MatrixXd J, C, K;                        // kg·m², N·m·s/rad, N·m/rad
  /// Number of free-free connected parts (each has one rigid-body mode unless grounded).
  int free_parts = 0;
  int parts = 0;

  int size() const { return static_cast<int>(dof_names.size()); }
  /// Index of the DOF holding `node` (a node name or a DOF name). @throws InputError.
  int dof_of(const std::string& node) const;
};

/// Assembles J, C, K from the network in its current gear and clutch state (eq 4.22–4.26).
/// @throws InputError if the network is invalid.
System assemble(const Network& network, const AssembleOptions& options = {});

/// Speed of every DOF relative to DOF `reference` (ω_dof / ω_ref), propagated through the shaft
/// ratios of its connected part; 0 for DOFs in other parts.
Eigen::VectorXd speed_ratios(const System& system, int reference);

/// The same system reflected to the shaft of DOF `reference`: θ_n = s_n φ_n with s the speed
/// ratios, J' = S J S, C' = S C S, K' = S K S (S = diag s). Natural frequencies are unchanged;
/// inertias and stiffnesses read as if every DOF turned at the reference speed.
System reflect_to(const System& system, int reference);

/// Model reduction: the named shafts become rigid (their two ends merge into one DOF, with the
/// shaft's ratio reflected), the rest is unchanged. Default: the network's reduction_rigid_shafts.
/// @throws InputError for an unknown shaft.
Network reduce(const Network& network, const std::vector<std::string>& rigid_shafts = {});

}  // namespace hhv::vibration

namespace hhv::vibration {

/// The network as TOML text that parse_network() reads back to the same network (current gear and
/// clutch states; mass_kg/radius_m kept for the vehicle node). Used for result-file metadata and to
/// write calibrated presets.
std::string to_toml(const Network& network);

/// Finds a driveline by preset name (`phhv6`, `phhv14`, `original6`, ...) or file path (contains '/'
/// or ends in .toml). Names resolve to drivelines/NAME.toml under each $HHV_DATA_PATH entry, then
/// the project's data/ folder. @throws InputError listing the presets found.
Network load_driveline(const std::string& name_or_path);

}  // namespace hhv::vibration
