#include "protocol/SceneLoader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "base/Error.hpp"
#include "scene.pb.h"

namespace flexdie {
namespace {

namespace pb = google::protobuf;

class CollectErrors : public pb::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string file) : file_(std::move(file)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (first_.empty())
      first_ = file_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
               message;
  }
  const std::string& first() const { return first_; }

 private:
  std::string file_;
  std::string first_;
};

struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    std::ostringstream out;
    out << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    return out.str();
  }
};
constexpr double kInf = std::numeric_limits<double>::infinity();
const Range kPositive{0, kInf, true, true};

// A message of the scene with where it stands in the file.
struct Node {
  const pb::Message& message;
  const pb::TextFormat::ParseInfoTree* tree;  // may be null for absent messages
  std::string path;                           // e.g. "sheet.material"
  pb::TextFormat::ParseLocation location;     // where the message starts
};

class SceneReader {
 public:
  explicit SceneReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const pb::TextFormat::ParseLocation& at, const std::string& what) const {
    throw UserError(file_ + ":" + std::to_string(at.line + 1) + ":" +
                    std::to_string(at.column + 1) + ": " + what);
  }

  const pb::FieldDescriptor* field(const Node& node, const char* name) const {
    const auto* f = node.message.GetDescriptor()->FindFieldByName(name);
    FLEXDIE_ASSERT(f != nullptr, std::string("scene schema has no field ") + name);
    return f;
  }
  bool has(const Node& node, const char* name) const {
    return node.message.GetReflection()->HasField(node.message, field(node, name));
  }
  pb::TextFormat::ParseLocation where(const Node& node, const char* name, int index = -1) const {
    if (node.tree) {
      const auto loc = node.tree->GetLocation(field(node, name), index);
      if (loc.line >= 0) return loc;
    }
    return node.location;
  }
  std::string path(const Node& node, const char* name) const {
    return node.path.empty() ? name : node.path + "." + name;
  }

  Node child(const Node& node, const char* name, int index = -1) const {
    const auto* f = field(node, name);
    const auto* r = node.message.GetReflection();
    const pb::Message& m = index < 0 ? r->GetMessage(node.message, f)
                                     : r->GetRepeatedMessage(node.message, f, index);
    const auto* tree = node.tree ? node.tree->GetTreeForNested(f, index) : nullptr;
    std::string p = path(node, name);
    if (index >= 0) p.append("[").append(std::to_string(index)).append("]");
    return {m, tree, p, where(node, name, index)};
  }
  Node required(const Node& node, const char* name) const {
    if (!has(node, name)) fail(node.location, "missing block " + path(node, name) + " { ... }");
    return child(node, name);
  }
  int count(const Node& node, const char* name) const {
    return node.message.GetReflection()->FieldSize(node.message, field(node, name));
  }

  double number(const Node& node, const char* name, const Range& range,
                std::optional<double> fallback = std::nullopt) const {
    double v;
    if (!has(node, name)) {
      if (!fallback) fail(node.location, "missing field " + path(node, name));
      v = *fallback;
    } else {
      const auto* f = field(node, name);
      const auto* r = node.message.GetReflection();
      switch (f->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE: v = r->GetDouble(node.message, f); break;
        case pb::FieldDescriptor::CPPTYPE_INT32: v = r->GetInt32(node.message, f); break;
        case pb::FieldDescriptor::CPPTYPE_INT64: v = double(r->GetInt64(node.message, f)); break;
        case pb::FieldDescriptor::CPPTYPE_UINT32: v = r->GetUInt32(node.message, f); break;
        default: FLEXDIE_ASSERT(false, std::string("not a number field: ") + name);
      }
    }
    if (!std::isfinite(v) || !range.contains(v)) {
      std::ostringstream out;
      out << path(node, name) << " = " << v << " lies outside " << range.text();
      fail(where(node, name), out.str());
    }
    return v;
  }
  int integer(const Node& node, const char* name, const Range& range,
              std::optional<double> fallback = std::nullopt) const {
    return static_cast<int>(number(node, name, range, fallback));
  }
  bool flag(const Node& node, const char* name, bool fallback) const {
    if (!has(node, name)) return fallback;
    return node.message.GetReflection()->GetBool(node.message, field(node, name));
  }
  std::string text(const Node& node, const char* name,
                   std::optional<std::string> fallback = std::nullopt) const {
    if (!has(node, name)) {
      if (!fallback) fail(node.location, "missing field " + path(node, name));
      return *fallback;
    }
    return node.message.GetReflection()->GetString(node.message, field(node, name));
  }
  // Enum value; `unspecified` (0) is treated as absent.
  int enumeration(const Node& node, const char* name, std::optional<int> fallback) const {
    const int v = has(node, name)
                      ? node.message.GetReflection()->GetEnumValue(node.message, field(node, name))
                      : 0;
    if (v != 0) return v;
    if (!fallback) fail(where(node, name), "missing or unspecified field " + path(node, name));
    return *fallback;
  }

 private:
  std::string file_;
};

// ---- the blocks ----------------------------------------------------------------------------

ElastoplasticMaterial readElastoplastic(const SceneReader& in, const Node& node) {
  ElastoplasticMaterial m;
  m.E = in.number(node, "young_modulus", kPositive);
  m.nu = in.number(node, "poisson_ratio", {-1, 0.5, true, true});
  const Node swift = in.required(node, "swift");
  m.swift.K = in.number(swift, "k", kPositive);
  m.swift.n = in.number(swift, "n", {0, 1, false, true});
  m.swift.eps0 = in.number(swift, "eps0", {0, 1, true, true});
  return m;
}

SheetParameters readSheet(const SceneReader& in, const Node& node) {
  SheetParameters s;  // defaults live in the struct (base/SceneParameters.hpp)
  s.blank_radius = in.number(node, "blank_radius", kPositive);
  s.thickness = in.number(node, "thickness", {0, s.blank_radius, true, true});
  s.mid_surface_z = in.number(node, "mid_surface_z", {-kInf, kInf});
  s.elements = in.integer(node, "elements", {1, 100000});
  s.thickness_points = in.integer(node, "thickness_points", {5, 15}, s.thickness_points);
  s.material = readElastoplastic(in, in.required(node, "material"));
  s.clamped_edge = in.flag(node, "clamped_edge", s.clamped_edge);
  s.symmetry_axis = in.flag(node, "symmetry_axis", s.symmetry_axis);
  switch (in.enumeration(node, "fluid_pressure", scene::Sheet::NONE)) {
    case scene::Sheet::PRESSURE: s.pressure_control = FollowerPressureControl::Pressure; break;
    case scene::Sheet::POLE_RISE: s.pressure_control = FollowerPressureControl::PoleRise; break;
    default: s.pressure_control = FollowerPressureControl::None;
  }
  s.strain_increment_limit = in.number(node, "strain_increment_limit", {1e-6, 0.1}, s.strain_increment_limit);
  s.rotation_increment_limit_deg =
      in.number(node, "rotation_increment_limit_deg", {1e-3, 10}, s.rotation_increment_limit_deg);
  s.yield_step_floor = in.number(node, "yield_step_floor", {0, 0.1}, s.yield_step_floor);
  return s;
}

DieParameters readDie(const SceneReader& in, const Node& node) {
  DieParameters d;
  d.radius = in.number(node, "radius", kPositive);
  d.height = in.number(node, "height", kPositive);
  d.nodes_radial = in.integer(node, "nodes_radial", {2, 10000});
  d.nodes_axial = in.integer(node, "nodes_axial", {2, 10000});
  if (in.has(node, "hypoelastic")) {
    const Node m = in.child(node, "hypoelastic");
    d.hypoelastic = HypoelasticMaterial{in.number(m, "young_modulus", kPositive),
                                        in.number(m, "poisson_ratio", {-1, 0.5, true, true})};
  } else if (in.has(node, "mooney_rivlin")) {
    const Node m = in.child(node, "mooney_rivlin");
    MooneyRivlinMaterial mr;
    mr.C10 = in.number(m, "c10", {0, kInf});
    mr.C01 = in.number(m, "c01", {0, kInf});
    mr.bulk_modulus = in.number(m, "bulk_modulus", kPositive);
    mr.volumetric = in.enumeration(m, "volumetric", scene::MooneyRivlinMaterial::QUADRATIC) ==
                            scene::MooneyRivlinMaterial::SIMO_TAYLOR
                        ? MooneyRivlinMaterial::Volumetric::SimoTaylor
                        : MooneyRivlinMaterial::Volumetric::Quadratic;
    if (!(mr.C10 + mr.C01 > 0)) in.fail(m.location, node.path + ".mooney_rivlin: c10 + c01 must be > 0");
    d.mooney_rivlin = mr;
  } else {
    in.fail(node.location, "die: missing material block, hypoelastic { ... } or mooney_rivlin { ... }");
  }
  if (in.has(node, "meshfree")) {
    const Node m = in.child(node, "meshfree");
    auto& mf = d.meshfree;
    mf.basis = in.enumeration(m, "basis", mf.basis == MlsBasis::Quadratic ? scene::Meshfree::QUADRATIC : scene::Meshfree::LINEAR) == scene::Meshfree::QUADRATIC
                   ? MlsBasis::Quadratic : MlsBasis::Linear;
    mf.weight = in.enumeration(m, "weight", scene::Meshfree::CUBIC_SPLINE) ==
                        scene::Meshfree::QUARTIC_SPLINE
                    ? MlsWeight::QuarticSpline : MlsWeight::CubicSpline;
    mf.dilation = in.number(m, "dilation", {1.0, 5.0}, mf.dilation);
    mf.integration = in.enumeration(m, "integration", scene::Meshfree::BACKGROUND_CELLS) ==
                             scene::Meshfree::STABILIZED_NODAL
                         ? DieIntegration::StabilizedNodal : DieIntegration::BackgroundCells;
    mf.gauss_order = in.integer(m, "gauss_order", {1, 6}, mf.gauss_order);
    mf.volumetric_projection = in.flag(m, "volumetric_projection", mf.volumetric_projection);
    mf.cell_intervals = in.integer(m, "cell_intervals", {1, 4}, mf.cell_intervals);
    mf.nodal_stabilization = in.number(m, "nodal_stabilization", {0, 10}, mf.nodal_stabilization);
  }
  if (in.has(node, "perturbation")) {
    const Node p = in.child(node, "perturbation");
    d.perturbation.fraction = in.number(p, "fraction", {0, 0.45});
    d.perturbation.seed = static_cast<unsigned>(in.number(p, "seed", {0, 4294967295.0}, d.perturbation.seed));
  }
  d.boundary_penalty_factor = in.number(node, "boundary_penalty_factor", {1, 1e12}, d.boundary_penalty_factor);
  d.container_wall = in.flag(node, "container_wall", d.container_wall);
  d.wall_surface_depth = in.number(node, "wall_surface_depth", {0, d.height}, d.wall_surface_depth);
  d.interface_shift = in.number(node, "interface_shift", {0, 100}, d.interface_shift);
  d.tangent_reuse = in.integer(node, "tangent_reuse", {0, 10}, d.tangent_reuse);
  d.piston = in.flag(node, "piston", d.piston);
  d.strain_increment_limit = in.number(node, "strain_increment_limit", {1e-6, 0.1}, d.strain_increment_limit);
  d.strain_increment_cell_mean = in.flag(node, "strain_increment_cell_mean", d.strain_increment_cell_mean);
  return d;
}

RigidToolParameters readRigidTool(const SceneReader& in, const Node& node) {
  RigidToolParameters t;
  t.name = in.text(node, "name");
  const int pieces = in.count(node, "piece");
  if (pieces == 0) in.fail(node.location, node.path + ": a rigid tool needs at least one piece");
  for (int i = 0; i < pieces; ++i) {
    const Node p = in.child(node, "piece", i);
    RigidToolParameters::Piece piece;
    if (in.has(p, "segment")) {
      const Node s = in.child(p, "segment");
      const Range any{-kInf, kInf};
      piece.segment = RigidSegment{in.number(s, "r0", any), in.number(s, "z0", any),
                                   in.number(s, "r1", any), in.number(s, "z1", any)};
    } else if (in.has(p, "arc")) {
      const Node a = in.child(p, "arc");
      const Range any{-kInf, kInf};
      piece.arc = RigidArc{in.number(a, "centre_r", any), in.number(a, "centre_z", any),
                           in.number(a, "radius", kPositive), in.number(a, "start_deg", any),
                           in.number(a, "end_deg", any)};
    } else {
      in.fail(p.location, p.path + ": a piece is a segment { ... } or an arc { ... }");
    }
    t.pieces.push_back(piece);
  }
  t.outward_side = in.integer(node, "outward_side", {-1, 1}, t.outward_side);
  if (t.outward_side == 0) in.fail(in.where(node, "outward_side"), node.path + ".outward_side must be +1 or -1");
  return t;
}

SpringChainParameters readSpringChain(const SceneReader& in, const Node& node,
                                      std::vector<std::string>& command) {
  SpringChainParameters c;
  c.role = in.text(node, "role");
  c.nodes = in.integer(node, "nodes", {3, 10000}, c.nodes);
  c.x0 = in.number(node, "x0", {-kInf, kInf}, c.x0);
  c.spacing = in.number(node, "spacing", {-kInf, kInf}, c.spacing);
  if (c.spacing == 0) in.fail(in.where(node, "spacing"), node.path + ".spacing must not be 0");
  c.stiffness = in.number(node, "stiffness", kPositive, c.stiffness);
  c.cubic = in.number(node, "cubic", {0, kInf}, c.cubic);
  c.interface_nodes = in.integer(node, "interface_nodes", {1, double(c.nodes - 1)}, c.interface_nodes);
  c.driven = in.flag(node, "driven", c.driven);
  c.elongation_increment_limit = in.number(node, "elongation_increment_limit", kPositive, c.elongation_increment_limit);
  const int n = in.count(node, "command");
  if (n == 0) in.fail(node.location, "missing field " + node.path + ".command (the program to run)");
  const auto* f = in.field(node, "command");
  for (int i = 0; i < n; ++i)
    command.push_back(node.message.GetReflection()->GetRepeatedString(node.message, f, i));
  return c;
}

void readCoupling(const SceneReader& in, const Node& root, SceneParameters& scene) {
  for (int i = 0; i < in.count(root, "contact"); ++i) {
    const Node c = in.child(root, "contact", i);
    scene.contacts.push_back({in.text(c, "slave"), in.text(c, "master"),
                              in.number(c, "friction", {0, 2}, ContactPairParameters{}.friction)});
  }
  for (int i = 0; i < in.count(root, "tie"); ++i) {
    const Node t = in.child(root, "tie", i);
    scene.ties.push_back(
        {in.text(t, "first"), in.text(t, "second"), in.number(t, "stiffness", kPositive)});
  }
  const Node loading = in.required(root, "loading");
  switch (in.enumeration(loading, "control", std::nullopt)) {
    case scene::Loading::PRESSURE: scene.loading.control = LoadControl::Pressure; break;
    case scene::Loading::POLE_RISE: scene.loading.control = LoadControl::PoleRise; break;
    default: scene.loading.control = LoadControl::Stroke;
  }
  scene.loading.trial_increment = in.number(loading, "trial_increment", kPositive);

  const Node end = in.required(root, "end");
  if (in.has(end, "bulge_height")) scene.end.bulge_height = in.number(end, "bulge_height", kPositive);
  if (in.has(end, "stroke")) scene.end.stroke = in.number(end, "stroke", kPositive);
  if (in.has(end, "increments")) scene.end.increments = in.integer(end, "increments", {1, 1e9});
  scene.end.max_increments = static_cast<long>(in.number(end, "max_increments", {1, 1e9}, double(scene.end.max_increments)));
  if (!scene.end.bulge_height && !scene.end.stroke && !scene.end.increments)
    in.fail(end.location, "end: give at least one of bulge_height, stroke, increments");

  if (in.has(root, "report")) {
    const Node r = in.child(root, "report");
    const auto* f = in.field(r, "bulge_heights");
    double last = 0;
    for (int i = 0; i < in.count(r, "bulge_heights"); ++i) {
      const double h = r.message.GetReflection()->GetRepeatedDouble(r.message, f, i);
      if (!(h > last)) in.fail(in.where(r, "bulge_heights", i), "report.bulge_heights must be positive and increasing");
      scene.reported_heights.push_back(last = h);
    }
  }
  scene.output.folder = "out/" + scene.name;
  if (in.has(root, "output")) {
    const Node o = in.child(root, "output");
    scene.output.folder = in.text(o, "folder", scene.output.folder);
    scene.output.vtk = in.flag(o, "vtk", false);
    scene.output.plots = in.flag(o, "plots", false);
    scene.output.coupling_study = in.flag(o, "coupling_study", false);
  }
  if (in.has(root, "numerics")) {
    const Node n = in.child(root, "numerics");
    auto& num = scene.numerics;
    num.normal_penalty_factor = in.number(n, "normal_penalty_factor", {1e-3, 1e8}, num.normal_penalty_factor);
    num.tangential_penalty_factor = in.number(n, "tangential_penalty_factor", {1e-3, 1e8}, num.tangential_penalty_factor);
    num.min_step_fraction = in.number(n, "min_step_fraction", {1e-12, 0.1}, num.min_step_fraction);
    num.max_penetration_fraction =
        in.number(n, "max_penetration_fraction", {1e-6, 1.0}, num.max_penetration_fraction);
    num.handshake_timeout_s = in.number(n, "handshake_timeout_s", kPositive, num.handshake_timeout_s);
    num.reply_timeout_s = in.number(n, "reply_timeout_s", {0, kInf}, num.reply_timeout_s);
    num.equilibrium_iterations =
        in.integer(n, "equilibrium_iterations", {0, 10}, num.equilibrium_iterations);
  }
}

}  // namespace

SceneParameters parseScene(const std::string& text, const std::string& source_name) {
  scene::Scene message;
  pb::TextFormat::Parser parser;
  CollectErrors errors(source_name);
  pb::TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &message))
    throw UserError(errors.first().empty() ? source_name + ": not a valid scene" : errors.first());

  const SceneReader in(source_name);
  const Node root{message, &tree, "", {0, 0}};
  SceneParameters scene;
  scene.source_file = source_name;
  scene.name = in.text(root, "name");
  if (!std::regex_match(scene.name, std::regex("[a-z0-9_]+")))
    in.fail(in.where(root, "name"), "name '" + scene.name + "' must match [a-z0-9_]+");
  scene.description = in.text(root, "description", "");

  if (in.has(root, "sheet")) {
    const Node s = in.child(root, "sheet");
    scene.sheet = readSheet(in, s);
    scene.participants.push_back({"sheet", {}});
    if (in.has(s, "executable")) scene.participants.back().command = {in.text(s, "executable")};
  }
  if (in.has(root, "die")) {
    const Node d = in.child(root, "die");
    scene.die = readDie(in, d);
    scene.participants.push_back({"die", {}});
    if (in.has(d, "executable")) scene.participants.back().command = {in.text(d, "executable")};
  }
  for (int i = 0; i < in.count(root, "rigid_tool"); ++i)
    scene.rigid_tools.push_back(readRigidTool(in, in.child(root, "rigid_tool", i)));
  std::set<std::string> roles;
  for (const auto& p : scene.participants) roles.insert(p.role);
  for (int i = 0; i < in.count(root, "spring_chain"); ++i) {
    const Node c = in.child(root, "spring_chain", i);
    std::vector<std::string> command;
    scene.spring_chains.push_back(readSpringChain(in, c, command));
    if (!roles.insert(scene.spring_chains.back().role).second)
      in.fail(c.location, "role '" + scene.spring_chains.back().role + "' is used twice");
    scene.participants.push_back({scene.spring_chains.back().role, command});
  }
  if (scene.participants.empty())
    in.fail(root.location, "the scene has no participant body (sheet, die or spring_chain)");
  readCoupling(in, root, scene);
  // Nothing is built that the scene does not ask for: the sheet declares a face as an interface
  // surface only when a contact pair names it.
  if (scene.sheet)
    for (const auto& c : scene.contacts)
      for (const std::string& side : {c.slave, c.master}) {
        if (side == "sheet.bottom") scene.sheet->bottom_face_contact = true;
        if (side == "sheet.top") scene.sheet->top_face_contact = true;
      }
  return scene;
}

SceneParameters loadScene(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw UserError("cannot open scene file '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return parseScene(text.str(), path);
}

std::string sceneText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace flexdie
