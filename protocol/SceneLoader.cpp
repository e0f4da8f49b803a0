#include "protocol/SceneLoader.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "base/Error.hpp"
#include "base/ResidualForceCorrection.hpp"
#include "protocol/SceneReader.hpp"

namespace flexdie {
namespace {

using namespace scene_reader;

// A scene's or a role's name: one or more of a-z, 0-9 and _ (the pattern [a-z0-9_]+ the errors
// quote).
bool isName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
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
  if (t.outward_side == 0)
    in.fail(in.where(node, "outward_side"), node.path + ".outward_side must be +1 or -1");
  return t;
}

std::vector<ParticipantLaunch> readParticipants(const SceneReader& in, const Node& root) {
  std::vector<ParticipantLaunch> participants;
  std::set<std::string> roles;
  for (int i = 0; i < in.count(root, "participant"); ++i) {
    const Node p = in.child(root, "participant", i);
    ParticipantLaunch launch;
    launch.role = in.text(p, "role");
    if (!isName(launch.role))
      in.fail(in.where(p, "role"), p.path + ".role '" + launch.role + "' must match [a-z0-9_]+");
    if (!roles.insert(launch.role).second)
      in.fail(in.where(p, "role"), "role '" + launch.role + "' is used twice");
    const auto* f = in.field(p, "command");
    for (int k = 0; k < in.count(p, "command"); ++k)
      launch.command.push_back(p.message.GetReflection()->GetRepeatedString(p.message, f, k));
    participants.push_back(std::move(launch));
  }
  if (participants.empty())
    in.fail(root.location, "the scene has no participant { role: ... } block");
  return participants;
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
    case scene::Loading::PRESSURE:
      scene.loading.control = LoadControl::Pressure;
      break;
    case scene::Loading::POLE_RISE:
      scene.loading.control = LoadControl::PoleRise;
      break;
    default:
      scene.loading.control = LoadControl::Stroke;
  }
  scene.loading.trial_increment = in.number(loading, "trial_increment", kPositive);

  const Node end = in.required(root, "end");
  if (in.has(end, "bulge_height"))
    scene.end.bulge_height = in.number(end, "bulge_height", kPositive);
  if (in.has(end, "stroke")) scene.end.stroke = in.number(end, "stroke", kPositive);
  if (in.has(end, "increments")) scene.end.increments = in.integer(end, "increments", {1, 1e9});
  scene.end.max_increments = static_cast<long>(
      in.number(end, "max_increments", {1, 1e9}, double(scene.end.max_increments)));
  if (!scene.end.bulge_height && !scene.end.stroke && !scene.end.increments)
    in.fail(end.location, "end: give at least one of bulge_height, stroke, increments");

  if (in.has(root, "report")) {
    const Node r = in.child(root, "report");
    const auto* f = in.field(r, "bulge_heights");
    double last = 0;
    for (int i = 0; i < in.count(r, "bulge_heights"); ++i) {
      const double h = r.message.GetReflection()->GetRepeatedDouble(r.message, f, i);
      if (!(h > last))
        in.fail(in.where(r, "bulge_heights", i),
                "report.bulge_heights must be positive and increasing");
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
    scene.output.checkpoint_every_increments =
        in.integer(o, "checkpoint_every_increments", {0, 1e9}, 0);
    scene.output.checkpoint_every_seconds =
        in.number(o, "checkpoint_every_seconds", {0, 1e9}, scene.output.checkpoint_every_seconds);
  }
  if (in.has(root, "numerics")) {
    const Node n = in.child(root, "numerics");
    auto& num = scene.numerics;
    num.normal_penalty_factor =
        in.number(n, "normal_penalty_factor", {1e-3, 1e8}, num.normal_penalty_factor);
    num.tangential_penalty_factor =
        in.number(n, "tangential_penalty_factor", {1e-3, 1e8}, num.tangential_penalty_factor);
    num.min_step_fraction = in.number(n, "min_step_fraction", {1e-12, 0.1}, num.min_step_fraction);
    num.max_penetration_fraction =
        in.number(n, "max_penetration_fraction", {1e-6, 1.0}, num.max_penetration_fraction);
    num.handshake_timeout_s =
        in.number(n, "handshake_timeout_s", kPositive, num.handshake_timeout_s);
    num.reply_timeout_s = in.number(n, "reply_timeout_s", {0, kInf}, num.reply_timeout_s);
    num.equilibrium_iterations =
        in.integer(n, "equilibrium_iterations", {0, 10}, num.equilibrium_iterations);
    num.residual_tolerance = in.number(n, "residual_tolerance", {0, 1.0}, num.residual_tolerance);
    num.contact_geometric_stiffness =
        in.flag(n, "contact_geometric_stiffness", num.contact_geometric_stiffness);
    num.slip_onset_lookahead =
        in.number(n, "slip_onset_lookahead", {0.0, 1.0}, num.slip_onset_lookahead);
    num.residual_step_fraction_floor =
        in.number(n, "residual_step_fraction_floor", {kResidualStepFractionFloor, 1.0},
                  num.residual_step_fraction_floor);
  }
}

}  // namespace

SceneParameters parseScene(const std::string& text, const std::string& source_name) {
  const auto parsed = parseSceneText(text, source_name, Bodies::None);
  const SceneReader in(source_name);
  const Node root{parsed->message, &parsed->tree, "", {0, 0}};
  SceneParameters scene;
  scene.source_file = source_name;
  scene.name = in.text(root, "name");
  if (!isName(scene.name))
    in.fail(in.where(root, "name"), "name '" + scene.name + "' must match [a-z0-9_]+");
  scene.description = in.text(root, "description", "");
  scene.participants = readParticipants(in, root);
  for (int i = 0; i < in.count(root, "rigid_tool"); ++i)
    scene.rigid_tools.push_back(readRigidTool(in, in.child(root, "rigid_tool", i)));
  readCoupling(in, root, scene);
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
