#include "vibration/network.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "core/config.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"

namespace hhv::vibration {
namespace {

constexpr const char* kGround = "ground";

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// ---------------------------------------------------------------- TOML reading helpers

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& key, const std::string& rule, const toml::node* node = nullptr) const {
    std::string where = source;
    if (node != nullptr && node->source().begin) where += ":" + std::to_string(node->source().begin.line);
    throw InputError(where + ": " + key + ": " + rule);
  }

  void only_keys(const toml::table& table, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : table) {
      if (!allowed.contains(std::string(k.str()))) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(prefix + std::string(k.str()), "unknown key (allowed: " + list + ")", &v);
      }
    }
  }

  std::string string(const toml::table& t, const std::string& prefix, const std::string& key, bool required,
                     const std::string& fallback = {}) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (required) fail(prefix + key, "missing (a string)");
      return fallback;
    }
    if (!n->is_string()) fail(prefix + key, "must be a string", n);
    return n->value<std::string>().value();
  }

  std::optional<double> number(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_number()) fail(prefix + key, "must be a number", n);
    double v = *config::toml_number(*n);
    if (!std::isfinite(v)) fail(prefix + key, "must be finite", n);
    return v;
  }

  double positive(const toml::table& t, const std::string& prefix, const std::string& key) const {
    auto v = number(t, prefix, key);
    if (!v) fail(prefix + key, "missing (a number > 0)");
    if (!(*v > 0.0)) fail(prefix + key, "= " + fmt(*v) + " must be > 0", t.get(key));
    return *v;
  }

  double non_negative(const toml::table& t, const std::string& prefix, const std::string& key) const {
    auto v = number(t, prefix, key);
    if (!v) return 0.0;
    if (*v < 0.0) fail(prefix + key, "= " + fmt(*v) + " must be >= 0", t.get(key));
    return *v;
  }

  bool boolean(const toml::table& t, const std::string& prefix, const std::string& key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return fallback;
    if (!n->is_boolean()) fail(prefix + key, "must be true or false", n);
    return n->value<bool>().value();
  }

  const toml::array* array_of_tables(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    const toml::array* a = n->as_array();
    if (a == nullptr || !a->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]])", n);
    return a;
  }
};

}  // namespace

const Inertia* Network::find_inertia(const std::string& node) const {
  for (const auto& i : inertias) {
    if (i.name == node) return &i;
  }
  return nullptr;
}
Inertia* Network::find_inertia(const std::string& node) {
  for (auto& i : inertias) {
    if (i.name == node) return &i;
  }
  return nullptr;
}

void validate(const Network& net, const std::string& source) {
  auto fail = [&](const std::string& key, const std::string& rule) {
    throw InputError(source + ": " + key + ": " + rule);
  };
  std::set<std::string> nodes;
  if (net.inertias.empty()) fail("inertia", "the network has no inertia");
  for (std::size_t i = 0; i < net.inertias.size(); ++i) {
    const auto& in = net.inertias[i];
    const std::string key = "inertia[" + std::to_string(i) + "]";
    if (in.name.empty()) fail(key + ".name", "missing");
    if (in.name == kGround) fail(key + ".name", "'ground' is reserved for the fixed frame");
    if (!nodes.insert(in.name).second) fail(key + ".name", "duplicate node '" + in.name + "'");
    if (!positive_finite(in.inertia)) fail(key + ".inertia_kg_m2", "= " + fmt(in.inertia) + " must be > 0");
  }
  auto known = [&](const std::string& n) { return n == kGround || nodes.contains(n); };
  std::set<std::string> links;
  for (std::size_t i = 0; i < net.shafts.size(); ++i) {
    const auto& s = net.shafts[i];
    const std::string key = "shaft[" + std::to_string(i) + "] '" + s.name + "'";
    if (s.name.empty()) fail("shaft[" + std::to_string(i) + "].name", "missing");
    if (!links.insert(s.name).second) fail(key, "duplicate shaft/clutch name");
    if (!known(s.from)) fail(key + ".from", "unknown node '" + s.from + "'");
    if (!known(s.to)) fail(key + ".to", "unknown node '" + s.to + "'");
    if (s.from == s.to) fail(key, "connects a node to itself");
    if (!positive_finite(s.stiffness)) fail(key + ".stiffness_Nm_per_rad", "= " + fmt(s.stiffness) + " must be > 0");
    if (!(std::isfinite(s.damping) && s.damping >= 0.0))
      fail(key + ".damping_Nms_per_rad", "= " + fmt(s.damping) + " must be >= 0");
    if (!s.gearbox_ratio && !positive_finite(s.ratio)) fail(key + ".ratio", "= " + fmt(s.ratio) + " must be > 0");
    if (s.gearbox_ratio && net.gear_ratios.empty()) fail(key + ".ratio", "\"gearbox\" needs [gearbox] ratios");
  }
  for (std::size_t i = 0; i < net.clutches.size(); ++i) {
    const auto& c = net.clutches[i];
    const std::string key = "clutch[" + std::to_string(i) + "] '" + c.name + "'";
    if (c.name.empty()) fail("clutch[" + std::to_string(i) + "].name", "missing");
    if (!links.insert(c.name).second) fail(key, "duplicate shaft/clutch name");
    if (!nodes.contains(c.from)) fail(key + ".from", "unknown node '" + c.from + "'");
    if (!nodes.contains(c.to)) fail(key + ".to", "unknown node '" + c.to + "'");
    if (c.from == c.to) fail(key, "connects a node to itself");
    if (!positive_finite(c.ratio)) fail(key + ".ratio", "= " + fmt(c.ratio) + " must be > 0");
    if (c.gearbox_ratio && net.gear_ratios.empty()) fail(key + ".ratio", "\"gearbox\" needs [gearbox] ratios");
  }
  for (std::size_t g = 0; g < net.gear_ratios.size(); ++g) {
    if (!positive_finite(net.gear_ratios[g])) fail("gearbox.ratios[" + std::to_string(g) + "]", "must be > 0");
  }
  if (!net.gear_ratios.empty() && (net.gear < 1 || net.gear > static_cast<int>(net.gear_ratios.size())))
    fail("gearbox.gear", "= " + std::to_string(net.gear) + " must be in 1.." + std::to_string(net.gear_ratios.size()));
  if (!net.vehicle_node.empty()) {
    const Inertia* v = net.find_inertia(net.vehicle_node);
    if (v == nullptr) fail("vehicle_node", "unknown node '" + net.vehicle_node + "'");
  }
  for (const auto& [mode, states] : net.modes) {
    for (const auto& [clutch, engaged] : states) {
      bool found = false;
      for (const auto& c : net.clutches) found = found || c.name == clutch;
      if (!found) fail("modes." + mode + "." + clutch, "unknown clutch '" + clutch + "'");
    }
  }
  for (const auto& r : net.reduction_rigid_shafts) {
    bool found = false;
    for (const auto& s : net.shafts) found = found || s.name == r;
    if (!found) fail("reduction.rigid_shafts", "unknown shaft '" + r + "'");
  }
}

void apply_mode(Network& net, const std::string& mode) {
  std::string list;
  for (const auto& [name, states] : net.modes) {
    list += (list.empty() ? "" : ", ") + name;
    if (name != mode) continue;
    for (auto& c : net.clutches) {
      if (auto it = states.find(c.name); it != states.end()) c.engaged = it->second;
    }
    net.mode = mode;
    return;
  }
  throw InputError("network '" + net.name + "': unknown mode '" + mode +
                   "' (valid: " + (list.empty() ? std::string("none defined") : list) + ")");
}

void set_gear(Network& net, int gear) {
  if (net.gear_ratios.empty())
    throw InputError("network '" + net.name + "' has no gearbox: there is no gear to select");
  if (gear < 1 || gear > static_cast<int>(net.gear_ratios.size()))
    throw InputError("gear " + std::to_string(gear) + " must be in 1.." + std::to_string(net.gear_ratios.size()));
  net.gear = gear;
}

void set_vehicle_mass(Network& net, double mass_kg) {
  Inertia* v = net.vehicle_node.empty() ? nullptr : net.find_inertia(net.vehicle_node);
  if (v == nullptr || !v->radius) {
    throw InputError("network '" + net.name + "' has no vehicle node with radius_m: its vehicle mass cannot be set");
  }
  if (!positive_finite(mass_kg)) throw InputError("vehicle mass " + fmt(mass_kg) + " kg must be > 0");
  v->mass = mass_kg;
  v->inertia = mass_kg * *v->radius * *v->radius;
}

void set_shaft_stiffness(Network& net, const std::string& shaft, double stiffness) {
  if (!positive_finite(stiffness)) throw InputError("stiffness " + fmt(stiffness) + " N*m/rad must be > 0");
  for (auto& s : net.shafts) {
    if (s.name == shaft) {
      s.stiffness = stiffness;
      return;
    }
  }
  throw InputError("network '" + net.name + "': unknown shaft '" + shaft + "'");
}

Network parse_network(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) +
                     ": TOML parse error: " + std::string(e.description()));
  }
  Reader r{source};
  r.only_keys(root, "",
              {"name", "description", "source", "vehicle_node", "gearbox", "inertia", "shaft", "clutch", "modes",
               "default_mode", "reduction"});
  Network net;
  net.name = r.string(root, "", "name", true);
  net.description = r.string(root, "", "description", false);
  net.vehicle_node = r.string(root, "", "vehicle_node", false);

  if (const toml::node* g = root.get("gearbox")) {
    const toml::table* gt = g->as_table();
    if (gt == nullptr) r.fail("gearbox", "must be a table", g);
    r.only_keys(*gt, "gearbox.", {"ratios", "gear"});
    const toml::array* ratios = gt->get_as<toml::array>("ratios");
    if (ratios == nullptr || ratios->empty()) r.fail("gearbox.ratios", "missing (an array of numbers > 0)", g);
    for (std::size_t i = 0; i < ratios->size(); ++i) {
      auto v = config::toml_number((*ratios)[i]);
      if (!v || !positive_finite(*v))
        r.fail("gearbox.ratios[" + std::to_string(i) + "]", "must be a number > 0", &(*ratios)[i]);
      net.gear_ratios.push_back(*v);
    }
    if (const toml::node* gear = gt->get("gear")) {
      auto v = gear->value<int64_t>();
      if (!gear->is_integer() || !v) r.fail("gearbox.gear", "must be an integer", gear);
      net.gear = static_cast<int>(*v);
    }
  }

  if (const toml::array* a = r.array_of_tables(root, "inertia")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *(*a)[i].as_table();
      const std::string p = "inertia[" + std::to_string(i) + "].";
      r.only_keys(t, p, {"name", "inertia_kg_m2", "mass_kg", "radius_m", "description"});
      Inertia in;
      in.name = r.string(t, p, "name", true);
      in.description = r.string(t, p, "description", false);
      const bool has_j = t.contains("inertia_kg_m2");
      const bool has_m = t.contains("mass_kg") || t.contains("radius_m");
      if (has_j == has_m) r.fail(p + "inertia_kg_m2", "give either inertia_kg_m2 or mass_kg and radius_m", &t);
      if (has_j) {
        in.inertia = r.positive(t, p, "inertia_kg_m2");
      } else {
        in.mass = r.positive(t, p, "mass_kg");
        in.radius = r.positive(t, p, "radius_m");
        in.inertia = *in.mass * *in.radius * *in.radius;
      }
      net.inertias.push_back(in);
    }
  }
  if (const toml::array* a = r.array_of_tables(root, "shaft")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *(*a)[i].as_table();
      const std::string p = "shaft[" + std::to_string(i) + "].";
      r.only_keys(t, p, {"name", "from", "to", "stiffness_Nm_per_rad", "damping_Nms_per_rad", "ratio", "description"});
      Shaft s;
      s.name = r.string(t, p, "name", true);
      s.from = r.string(t, p, "from", true);
      s.to = r.string(t, p, "to", true);
      s.description = r.string(t, p, "description", false);
      s.stiffness = r.positive(t, p, "stiffness_Nm_per_rad");
      s.damping = r.non_negative(t, p, "damping_Nms_per_rad");
      if (const toml::node* n = t.get("ratio")) {
        if (n->is_string()) {
          if (n->value<std::string>().value() != "gearbox")
            r.fail(p + "ratio", "must be a number > 0 or \"gearbox\"", n);
          s.gearbox_ratio = true;
        } else {
          s.ratio = r.positive(t, p, "ratio");
        }
      }
      net.shafts.push_back(s);
    }
  }
  if (const toml::array* a = r.array_of_tables(root, "clutch")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *(*a)[i].as_table();
      const std::string p = "clutch[" + std::to_string(i) + "].";
      r.only_keys(t, p, {"name", "from", "to", "engaged", "ratio", "description"});
      Clutch c;
      c.name = r.string(t, p, "name", true);
      c.from = r.string(t, p, "from", true);
      c.to = r.string(t, p, "to", true);
      c.engaged = r.boolean(t, p, "engaged", true);
      c.description = r.string(t, p, "description", false);
      if (const toml::node* n = t.get("ratio")) {
        if (!n->is_string() || n->value<std::string>().value() != "gearbox")
          r.fail(p + "ratio", "must be \"gearbox\" (a synchronizer in the selected gear) or left out", n);
        c.gearbox_ratio = true;
      }
      net.clutches.push_back(c);
    }
  }
  if (const toml::node* m = root.get("modes")) {
    const toml::table* mt = m->as_table();
    if (mt == nullptr) r.fail("modes", "must be a table of modes", m);
    for (const auto& [mode, states] : *mt) {
      const toml::table* st = states.as_table();
      if (st == nullptr) r.fail("modes." + std::string(mode.str()), "must be a table {clutch = true|false}", &states);
      std::map<std::string, bool> s;
      for (const auto& [clutch, engaged] : *st) {
        if (!engaged.is_boolean())
          r.fail("modes." + std::string(mode.str()) + "." + std::string(clutch.str()), "must be true or false",
                 &engaged);
        s[std::string(clutch.str())] = engaged.value<bool>().value();
      }
      net.modes.emplace_back(std::string(mode.str()), s);
    }
  }
  if (const toml::node* red = root.get("reduction")) {
    const toml::table* rt = red->as_table();
    if (rt == nullptr) r.fail("reduction", "must be a table", red);
    r.only_keys(*rt, "reduction.", {"rigid_shafts"});
    if (const toml::array* rs = rt->get_as<toml::array>("rigid_shafts")) {
      for (const auto& n : *rs) {
        if (!n.is_string()) r.fail("reduction.rigid_shafts", "must be an array of shaft names", &n);
        net.reduction_rigid_shafts.push_back(n.value<std::string>().value());
      }
    }
  }
  validate(net, source);
  const std::string default_mode = r.string(root, "", "default_mode", false);
  if (!default_mode.empty()) {
    try {
      apply_mode(net, default_mode);
    } catch (const InputError& e) {
      throw InputError(source + ": default_mode: " + e.what());
    }
  }
  return net;
}

Network load_network(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open driveline file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_network(ss.str(), path);
}

// ---------------------------------------------------------------- assembly

int System::dof_of(const std::string& node) const {
  for (int d = 0; d < size(); ++d) {
    if (dof_names[d] == node) return d;
    for (const auto& m : members[d]) {
      if (m == node) return d;
    }
  }
  std::string list;
  for (const auto& n : dof_names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("no node '" + node + "' in the assembled system (DOFs: " + list + ")");
}

System assemble(const Network& net, const AssembleOptions& options) {
  validate(net, net.name.empty() ? "network" : net.name);
  const int n_nodes = static_cast<int>(net.inertias.size());
  std::map<std::string, int> node_index;
  for (int i = 0; i < n_nodes; ++i) node_index[net.inertias[i].name] = i;

  // Rigid links (engaged clutches) → DOF groups with θ_member = scale θ_dof.
  struct Link {
    int other;
    double factor;  // θ_other = factor θ_this
  };
  std::vector<std::vector<Link>> adj(n_nodes);
  for (const auto& c : net.clutches) {
    if (!c.engaged) continue;
    const int a = node_index.at(c.from), b = node_index.at(c.to);
    const double r = c.gearbox_ratio ? net.gear_ratios.at(net.gear - 1) : c.ratio;
    adj[a].push_back({b, 1.0 / r});  // θ_b = θ_a / r
    adj[b].push_back({a, r});
  }
  std::vector<int> dof(n_nodes, -1);
  std::vector<double> scale(n_nodes, 0.0);
  System sys;
  for (int i = 0; i < n_nodes; ++i) {
    if (dof[i] >= 0) continue;
    const int d = static_cast<int>(sys.members.size());
    sys.members.emplace_back();
    sys.member_scale.emplace_back();
    std::vector<int> stack{i};
    dof[i] = d;
    scale[i] = 1.0;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      sys.members[d].push_back(net.inertias[u].name);
      sys.member_scale[d].push_back(scale[u]);
      for (const auto& l : adj[u]) {
        const double s = scale[u] * l.factor;
        if (dof[l.other] < 0) {
          dof[l.other] = d;
          scale[l.other] = s;
          stack.push_back(l.other);
        } else if (std::abs(scale[l.other] - s) > 1e-12 * std::abs(s)) {
          throw InputError("network '" + net.name + "': rigid connections around '" + net.inertias[u].name +
                           "' form a loop with inconsistent ratios");
        }
      }
    }
  }
  const int n_dof_all = static_cast<int>(sys.members.size());

  // Elements in all-DOF indexing.
  std::vector<Element> elements;
  for (const auto& s : net.shafts) {
    const double r = s.gearbox_ratio ? net.gear_ratios.at(net.gear - 1) : s.ratio;
    Element e;
    e.name = s.name;
    e.stiffness = s.stiffness;
    e.damping = s.damping;
    if (s.to != kGround) {
      const int nb = node_index.at(s.to);
      e.b = dof[nb];
      e.gb = scale[nb];
    }
    if (s.from != kGround) {
      const int na = node_index.at(s.from);
      e.a = dof[na];
      e.ga = -scale[na] / r;
    }
    if (e.a >= 0 && e.a == e.b) {  // both ends in one rigid group: the shaft cannot twist
      continue;
    }
    elements.push_back(e);
  }

  // Connected parts over DOFs.
  std::vector<int> part(n_dof_all, -1);
  std::vector<bool> grounded;
  int n_parts = 0;
  for (int d = 0; d < n_dof_all; ++d) {
    if (part[d] >= 0) continue;
    std::vector<int> stack{d};
    part[d] = n_parts;
    bool ground = false;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const auto& e : elements) {
        if (e.a != u && e.b != u) continue;
        const int o = (e.a == u) ? e.b : e.a;
        if (o < 0) {
          ground = true;
          continue;
        }
        if (part[o] < 0) {
          part[o] = n_parts;
          stack.push_back(o);
        }
      }
    }
    grounded.push_back(ground);
    ++n_parts;
  }

  // Selection and reindexing.
  std::vector<int> new_index(n_dof_all, -1);
  int keep_part = -1;
  if (!options.keep_part_with.empty()) {
    auto it = node_index.find(options.keep_part_with);
    if (it == node_index.end())
      throw InputError("network '" + net.name + "': unknown node '" + options.keep_part_with + "'");
    keep_part = part[dof[it->second]];
  }
  System out;
  for (int d = 0; d < n_dof_all; ++d) {
    if (keep_part >= 0 && part[d] != keep_part) continue;
    new_index[d] = out.size();
    std::string name;
    for (const auto& m : sys.members[d]) name += (name.empty() ? "" : "+") + m;
    out.dof_names.push_back(name);
    out.members.push_back(sys.members[d]);
    out.member_scale.push_back(sys.member_scale[d]);
  }
  for (int p = 0; p < n_parts; ++p) {
    if (keep_part >= 0 && p != keep_part) continue;
    ++out.parts;
    if (!grounded[p]) ++out.free_parts;
  }
  const int n = out.size();
  out.J = Eigen::MatrixXd::Zero(n, n);
  out.K = Eigen::MatrixXd::Zero(n, n);
  out.C = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n_nodes; ++i) {
    const int d = new_index[dof[i]];
    if (d >= 0) out.J(d, d) += net.inertias[i].inertia * scale[i] * scale[i];
  }
  for (auto e : elements) {
    const int a = e.a >= 0 ? new_index[e.a] : -1;
    const int b = e.b >= 0 ? new_index[e.b] : -1;
    if ((e.a >= 0 && a < 0) || (e.b >= 0 && b < 0)) continue;  // element of a dropped part
    e.a = a;
    e.b = b;
    if (a < 0) e.ga = 0.0;
    if (b < 0) e.gb = 0.0;
    const int idx[2] = {a, b};
    const double g[2] = {e.ga, e.gb};
    for (int x = 0; x < 2; ++x) {
      for (int y = 0; y < 2; ++y) {
        if (idx[x] < 0 || idx[y] < 0) continue;
        out.K(idx[x], idx[y]) += e.stiffness * g[x] * g[y];
        out.C(idx[x], idx[y]) += e.damping * g[x] * g[y];
      }
    }
    out.elements.push_back(e);
  }
  return out;
}

Eigen::VectorXd speed_ratios(const System& sys, int reference) {
  const int n = sys.size();
  HHV_ASSERT(reference >= 0 && reference < n);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  std::vector<bool> done(n, false);
  s(reference) = 1.0;
  done[reference] = true;
  std::vector<int> stack{reference};
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (const auto& e : sys.elements) {
      if (e.a < 0 || e.b < 0) continue;
      // A rigid rotation does not twist the element: ga θa + gb θb = 0.
      if (e.a == u && !done[e.b]) {
        s(e.b) = -e.ga / e.gb * s(u);
        done[e.b] = true;
        stack.push_back(e.b);
      } else if (e.b == u && !done[e.a]) {
        s(e.a) = -e.gb / e.ga * s(u);
        done[e.a] = true;
        stack.push_back(e.a);
      }
    }
  }
  return s;
}

System reflect_to(const System& sys, int reference) {
  const Eigen::VectorXd s = speed_ratios(sys, reference);
  System out = sys;
  const Eigen::MatrixXd S = s.asDiagonal();
  out.J = S * sys.J * S;
  out.K = S * sys.K * S;
  out.C = S * sys.C * S;
  for (int d = 0; d < sys.size(); ++d) {
    for (auto& m : out.member_scale[d]) m *= s(d);
  }
  for (auto& e : out.elements) {
    if (e.a >= 0) e.ga *= s(e.a);
    if (e.b >= 0) e.gb *= s(e.b);
  }
  return out;
}

Network reduce(const Network& net, const std::vector<std::string>& rigid_shafts) {
  const std::vector<std::string>& names = rigid_shafts.empty() ? net.reduction_rigid_shafts : rigid_shafts;
  Network out = net;
  out.shafts.clear();
  std::set<std::string> wanted(names.begin(), names.end());
  for (const auto& s : net.shafts) {
    if (!wanted.contains(s.name)) {
      out.shafts.push_back(s);
      continue;
    }
    wanted.erase(s.name);
    if (s.gearbox_ratio)
      throw InputError("reduce: shaft '" + s.name + "' carries the gearbox ratio; it cannot be made rigid");
    if (s.from == kGround || s.to == kGround)
      throw InputError("reduce: shaft '" + s.name + "' is grounded; it cannot be made rigid");
    Clutch c;
    c.name = s.name;
    c.from = s.from;
    c.to = s.to;
    c.engaged = true;
    c.ratio = s.ratio;
    c.description = "rigid (model reduction): " + s.description;
    out.clutches.push_back(c);
  }
  if (!wanted.empty()) throw InputError("reduce: unknown shaft '" + *wanted.begin() + "'");
  out.reduction_rigid_shafts.clear();
  out.name = net.name + "-reduced";
  return out;
}

}  // namespace hhv::vibration

namespace hhv::vibration {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string num(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::vector<std::filesystem::path> driveline_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("HHV_DATA_PATH"); env != nullptr) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string entry = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!entry.empty()) dirs.emplace_back(std::filesystem::path(entry) / "drivelines");
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  dirs.emplace_back(project_data_dir() / "drivelines");
  return dirs;
}

}  // namespace

std::string to_toml(const Network& net) {
  std::ostringstream o;
  o << "name = " << quoted(net.name) << "\n";
  if (!net.description.empty()) o << "description = " << quoted(net.description) << "\n";
  if (!net.vehicle_node.empty()) o << "vehicle_node = " << quoted(net.vehicle_node) << "\n";
  if (!net.mode.empty()) o << "default_mode = " << quoted(net.mode) << "\n";
  if (!net.gear_ratios.empty()) {
    o << "\n[gearbox]\nratios = [";
    for (std::size_t i = 0; i < net.gear_ratios.size(); ++i) o << (i ? ", " : "") << num(net.gear_ratios[i]);
    o << "]\ngear = " << net.gear << "\n";
  }
  for (const auto& in : net.inertias) {
    o << "\n[[inertia]]\nname = " << quoted(in.name) << "\n";
    if (in.mass && in.radius) {
      o << "mass_kg = " << num(*in.mass) << "\nradius_m = " << num(*in.radius) << "\n";
    } else {
      o << "inertia_kg_m2 = " << num(in.inertia) << "\n";
    }
    if (!in.description.empty()) o << "description = " << quoted(in.description) << "\n";
  }
  for (const auto& s : net.shafts) {
    o << "\n[[shaft]]\nname = " << quoted(s.name) << "\nfrom = " << quoted(s.from) << "\nto = " << quoted(s.to) << "\n";
    if (s.gearbox_ratio) {
      o << "ratio = \"gearbox\"\n";
    } else if (s.ratio != 1.0) {
      o << "ratio = " << num(s.ratio) << "\n";
    }
    o << "stiffness_Nm_per_rad = " << num(s.stiffness) << "\n";
    if (s.damping != 0.0) o << "damping_Nms_per_rad = " << num(s.damping) << "\n";
    if (!s.description.empty()) o << "description = " << quoted(s.description) << "\n";
  }
  for (const auto& c : net.clutches) {
    if (c.ratio != 1.0 && !c.gearbox_ratio) {
      // A rigid geared link (from reduce()) has no TOML form; write it as a very stiff shaft would
      // change the model, so refuse.
      throw InputError("to_toml: network '" + net.name + "' has a rigid geared link '" + c.name + "'");
    }
    o << "\n[[clutch]]\nname = " << quoted(c.name) << "\nfrom = " << quoted(c.from) << "\nto = " << quoted(c.to)
      << "\nengaged = " << (c.engaged ? "true" : "false") << "\n";
    if (c.gearbox_ratio) o << "ratio = \"gearbox\"\n";
    if (!c.description.empty()) o << "description = " << quoted(c.description) << "\n";
  }
  if (!net.modes.empty()) {
    o << "\n[modes]\n";
    for (const auto& [mode, states] : net.modes) {
      o << mode << " = {";
      bool first = true;
      for (const auto& [clutch, engaged] : states) {
        o << (first ? " " : ", ") << clutch << " = " << (engaged ? "true" : "false");
        first = false;
      }
      o << " }\n";
    }
  }
  if (!net.reduction_rigid_shafts.empty()) {
    o << "\n[reduction]\nrigid_shafts = [";
    for (std::size_t i = 0; i < net.reduction_rigid_shafts.size(); ++i)
      o << (i ? ", " : "") << quoted(net.reduction_rigid_shafts[i]);
    o << "]\n";
  }
  return o.str();
}

Network load_driveline(const std::string& name) {
  if (name.find('/') != std::string::npos || (name.size() > 5 && name.ends_with(".toml"))) return load_network(name);
  std::string available;
  std::string searched;
  for (const auto& dir : driveline_dirs()) {
    searched += (searched.empty() ? "" : ", ") + dir.string();
    const auto file = dir / (name + ".toml");
    if (std::filesystem::is_regular_file(file)) return load_network(file.string());
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".toml")
        available += (available.empty() ? "" : ", ") + entry.path().stem().string();
    }
  }
  throw InputError("unknown driveline '" + name + "': no " + name + ".toml in " + searched +
                   "; available: " + (available.empty() ? std::string("none") : available));
}

}  // namespace hhv::vibration
