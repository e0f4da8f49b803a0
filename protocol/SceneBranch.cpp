#include "protocol/SceneBranch.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "base/Error.hpp"
#include "die.pb.h"
#include "protocol/SceneLoader.hpp"
#include "protocol/SceneReader.hpp"
#include "sheet.pb.h"
#include "spring_chain.pb.h"

namespace flexdie {
namespace {

using namespace scene_reader;

// The settings a branch may change, by key: a scene field's path, or a body's path after the
// body's extension name (e.g. "flexdie.sheet.sheet.strain_increment_limit"). A key ending in
// '.' admits every field under it.
const char* const kNumericalSettings[] = {
    "name",
    "description",
    "loading.trial_increment",
    "end.",
    "report.bulge_heights",
    "output.",
    "numerics.",
    "flexdie.sheet.sheet.strain_increment_limit",
    "flexdie.sheet.sheet.rotation_increment_limit_deg",
    "flexdie.sheet.sheet.yield_step_floor",
    "flexdie.die.die.strain_increment_limit",
    "flexdie.die.die.strain_increment_cell_mean",
    "flexdie.die.die.tangent_reuse",
    "flexdie.stand_in.spring_chain.elongation_increment_limit",
};

bool numericalSetting(const std::string& key) {
  return std::any_of(std::begin(kNumericalSettings), std::end(kNumericalSettings),
                     [&](const std::string& allowed) {
                       return allowed.back() == '.' ? key.rfind(allowed, 0) == 0 : key == allowed;
                     });
}

struct Difference {
  std::string path;    // as the scene file's user reads it: "sheet.material.young_modulus"
  std::string key;     // for kNumericalSettings
  std::string change;  // "old -> new"
};

std::string valueText(const pb::Message& m, const pb::FieldDescriptor* f) {
  const pb::Reflection* r = m.GetReflection();
  std::string text;
  if (!f->is_repeated()) {
    if (!r->HasField(m, f)) return "(default)";
    pb::TextFormat::PrintFieldValueToString(m, f, -1, &text);
    return text;
  }
  text = "[";
  for (int i = 0; i < r->FieldSize(m, f); ++i) {
    std::string value;
    pb::TextFormat::PrintFieldValueToString(m, f, i, &value);
    text += (i ? ", " : "") + value;
  }
  return text + "]";
}

std::string joined(const std::string& path, const std::string& name) {
  return path.empty() ? name : path + "." + name;
}

// The set fields of a and b (extensions included), in field-number order.
std::vector<const pb::FieldDescriptor*> setFields(const pb::Message& a, const pb::Message& b) {
  std::vector<const pb::FieldDescriptor*> fa, fb;
  a.GetReflection()->ListFields(a, &fa);
  b.GetReflection()->ListFields(b, &fb);
  std::set<const pb::FieldDescriptor*> all(fa.begin(), fa.end());
  all.insert(fb.begin(), fb.end());
  std::vector<const pb::FieldDescriptor*> fields(all.begin(), all.end());
  std::sort(fields.begin(), fields.end(),
            [](const auto* x, const auto* y) { return x->number() < y->number(); });
  return fields;
}

class SceneComparison {
 public:
  // Every difference of the two messages under `path` (shown) and `key` (matched); the field
  // `skip` of the top level (the participants, compared by role) is left out.
  void compare(const pb::Message& a, const pb::Message& b, const std::string& path,
               const std::string& key, const pb::FieldDescriptor* skip = nullptr) {
    for (const pb::FieldDescriptor* f : setFields(a, b)) {
      if (f == skip) continue;
      const std::string name = f->is_extension() ? f->full_name() : f->name();
      // A body (an extension of Participant) is shown under its participant's role alone.
      const std::string sub_path = f->is_extension() ? path : joined(path, name);
      const std::string sub_key = f->is_extension() ? name : joined(key, name);
      if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        const std::string old_value = valueText(a, f), new_value = valueText(b, f);
        if (old_value != new_value)
          differences_.push_back({sub_path, sub_key, old_value + " -> " + new_value});
      } else if (!f->is_repeated()) {
        compare(a.GetReflection()->GetMessage(a, f), b.GetReflection()->GetMessage(b, f), sub_path,
                sub_key);
      } else {
        const int na = a.GetReflection()->FieldSize(a, f), nb = b.GetReflection()->FieldSize(b, f);
        if (na != nb) {
          differences_.push_back(
              {sub_path, sub_key, std::to_string(na) + " -> " + std::to_string(nb) + " entries"});
          continue;
        }
        for (int i = 0; i < na; ++i)
          compare(a.GetReflection()->GetRepeatedMessage(a, f, i),
                  b.GetReflection()->GetRepeatedMessage(b, f, i),
                  sub_path + "[" + std::to_string(i) + "]", sub_key);
      }
    }
  }

  // The participants by role: one missing in either scene is a difference, a body the coupler
  // cannot read (no extension it links) is named in `unknown_bodies`.
  void compareParticipants(const scene::Scene& a, const scene::Scene& b,
                           std::set<std::string>& unknown_bodies) {
    auto byRole = [](const scene::Scene& s) {
      std::map<std::string, const scene::Participant*> roles;
      for (const auto& p : s.participant()) roles[p.role()] = &p;
      return roles;
    };
    const auto old_roles = byRole(a), new_roles = byRole(b);
    for (const auto& [role, p] : old_roles)
      if (!new_roles.count(role))
        differences_.push_back({"participant " + role, "participant", "present -> absent"});
    for (const auto& [role, p] : new_roles) {
      const auto old = old_roles.find(role);
      if (old == old_roles.end()) {
        differences_.push_back({"participant " + role, "participant", "absent -> present"});
        continue;
      }
      for (const scene::Participant* q : {old->second, p}) {
        std::vector<const pb::FieldDescriptor*> fields;
        q->GetReflection()->ListFields(*q, &fields);
        if (std::none_of(fields.begin(), fields.end(),
                         [](const auto* f) { return f->is_extension(); }))
          unknown_bodies.insert(role);
      }
      compare(*old->second, *p, role, "participant");
    }
  }

  const std::vector<Difference>& differences() const { return differences_; }

 private:
  std::vector<Difference> differences_;
};

}  // namespace

std::map<std::string, std::string> sceneBranchChanges(const std::string& checkpoint_scene_text,
                                                      const std::string& checkpoint_scene_name,
                                                      const std::string& scene_file) {
  // The bodies this program can compare: referenced here so that their descriptors are linked.
  const pb::FieldDescriptor* bodies[] = {
      extensionOf(sheet::Sheet::descriptor(), "sheet"), extensionOf(die::Die::descriptor(), "die"),
      extensionOf(stand_in::SpringChain::descriptor(), "spring_chain")};
  FLEXDIE_ASSERT(bodies[0] && bodies[1] && bodies[2], "the bodies' descriptors are linked");
  const std::string text = sceneText(scene_file);
  if (text == checkpoint_scene_text) return {};
  const auto old_scene = parseSceneText(checkpoint_scene_text, checkpoint_scene_name);
  const auto new_scene = readSceneFile(scene_file);
  SceneComparison comparison;
  comparison.compare(old_scene->message, new_scene->message, "", "",
                     scene::Scene::descriptor()->FindFieldByName("participant"));
  std::set<std::string> unknown_bodies;
  comparison.compareParticipants(old_scene->message, new_scene->message, unknown_bodies);
  std::string refused;
  std::map<std::string, std::string> changes;
  for (const Difference& d : comparison.differences()) {
    if (numericalSetting(d.key))
      changes[d.path] = d.change;
    else
      refused += "\n  " + d.path + ": " + d.change;
  }
  for (const std::string& role : unknown_bodies)
    refused +=
        "\n  " + role + ": a body the coupler cannot compare (not a sheet, die or spring " +
        "chain); a branch with such a participant needs the checkpoint's scene file as it is";
  if (!refused.empty())
    throw UserError("cannot branch from the checkpoint of " + checkpoint_scene_name + ": " +
                    scene_file + " differs in more than numerical settings:" + refused +
                    "\nA branch may change only numerical settings (numerics, output, end, "
                    "report.bulge_heights, loading.trial_increment, the participants' step "
                    "limits and the die's tangent_reuse; docs/protocol.md, \"Checkpoint and "
                    "restart\"); a field written in one scene and left to its default in the "
                    "other counts as changed. Run a scene that differs otherwise anew.");
  return changes;
}

}  // namespace flexdie
