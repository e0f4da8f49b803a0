#include "protocol/SceneReader.hpp"

#include <google/protobuf/io/tokenizer.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "base/Error.hpp"

namespace flexdie::scene_reader {
namespace {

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

// Finds no extension: every body is skipped as of a type the program does not link.
class NoBodies : public pb::TextFormat::Finder {
 public:
  const pb::FieldDescriptor* FindExtension(pb::Message*, const std::string&) const override {
    return nullptr;
  }
  const pb::FieldDescriptor* FindExtensionByNumber(const pb::Descriptor*, int) const override {
    return nullptr;
  }
};

}  // namespace

std::string Range::text() const {
  std::ostringstream out;
  out << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return out.str();
}

std::unique_ptr<ParsedScene> parseSceneText(const std::string& text, const std::string& source_name,
                                            Bodies bodies) {
  auto scene = std::make_unique<ParsedScene>();
  scene->file = source_name;
  pb::TextFormat::Parser parser;
  CollectErrors errors(source_name);
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&scene->tree);
  // A body whose type this program does not link is another participant's business.
  parser.AllowUnknownExtension(true);
  static const NoBodies no_bodies;
  if (bodies == Bodies::None) parser.SetFinder(&no_bodies);
  if (!parser.ParseFromString(text, &scene->message))
    throw UserError(errors.first().empty() ? source_name + ": not a valid scene" : errors.first());
  return scene;
}

std::unique_ptr<ParsedScene> readSceneFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw UserError("cannot open scene file '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return parseSceneText(text.str(), path);
}

void SceneReader::fail(const pb::TextFormat::ParseLocation& at, const std::string& what) const {
  throw UserError(file_ + ":" + std::to_string(at.line + 1) + ":" + std::to_string(at.column + 1) +
                  ": " + what);
}

const pb::FieldDescriptor* SceneReader::field(const Node& node, const char* name) const {
  const auto* f = node.message.GetDescriptor()->FindFieldByName(name);
  FLEXDIE_ASSERT(f != nullptr, std::string("scene schema has no field ") + name);
  return f;
}

bool SceneReader::has(const Node& node, const char* name) const {
  return node.message.GetReflection()->HasField(node.message, field(node, name));
}

pb::TextFormat::ParseLocation SceneReader::where(const Node& node, const char* name,
                                                 int index) const {
  if (node.tree) {
    const auto loc = node.tree->GetLocation(field(node, name), index);
    if (loc.line >= 0) return loc;
  }
  return node.location;
}

std::string SceneReader::path(const Node& node, const char* name) const {
  return node.path.empty() ? name : node.path + "." + name;
}

Node SceneReader::child(const Node& node, const char* name, int index) const {
  const auto* f = field(node, name);
  const auto* r = node.message.GetReflection();
  const pb::Message& m =
      index < 0 ? r->GetMessage(node.message, f) : r->GetRepeatedMessage(node.message, f, index);
  const auto* tree = node.tree ? node.tree->GetTreeForNested(f, index) : nullptr;
  std::string p = path(node, name);
  if (index >= 0) p.append("[").append(std::to_string(index)).append("]");
  return {m, tree, p, where(node, name, index)};
}

Node SceneReader::required(const Node& node, const char* name) const {
  if (!has(node, name)) fail(node.location, "missing block " + path(node, name) + " { ... }");
  return child(node, name);
}

int SceneReader::count(const Node& node, const char* name) const {
  return node.message.GetReflection()->FieldSize(node.message, field(node, name));
}

double SceneReader::number(const Node& node, const char* name, const Range& range,
                           std::optional<double> fallback) const {
  double v;
  if (!has(node, name)) {
    if (!fallback) fail(node.location, "missing field " + path(node, name));
    v = *fallback;
  } else {
    const auto* f = field(node, name);
    const auto* r = node.message.GetReflection();
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        v = r->GetDouble(node.message, f);
        break;
      case pb::FieldDescriptor::CPPTYPE_INT32:
        v = r->GetInt32(node.message, f);
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        v = double(r->GetInt64(node.message, f));
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        v = r->GetUInt32(node.message, f);
        break;
      default:
        FLEXDIE_ASSERT(false, std::string("not a number field: ") + name);
    }
  }
  if (!std::isfinite(v) || !range.contains(v)) {
    std::ostringstream out;
    out << path(node, name) << " = " << v << " lies outside " << range.text();
    fail(where(node, name), out.str());
  }
  return v;
}

int SceneReader::integer(const Node& node, const char* name, const Range& range,
                         std::optional<double> fallback) const {
  return static_cast<int>(number(node, name, range, fallback));
}

bool SceneReader::flag(const Node& node, const char* name, bool fallback) const {
  if (!has(node, name)) return fallback;
  return node.message.GetReflection()->GetBool(node.message, field(node, name));
}

std::string SceneReader::text(const Node& node, const char* name,
                              std::optional<std::string> fallback) const {
  if (!has(node, name)) {
    if (!fallback) fail(node.location, "missing field " + path(node, name));
    return *fallback;
  }
  return node.message.GetReflection()->GetString(node.message, field(node, name));
}

int SceneReader::enumeration(const Node& node, const char* name,
                             std::optional<int> fallback) const {
  const int v = has(node, name)
                    ? node.message.GetReflection()->GetEnumValue(node.message, field(node, name))
                    : 0;
  if (v != 0) return v;
  if (!fallback) fail(where(node, name), "missing or unspecified field " + path(node, name));
  return *fallback;
}

Node SceneReader::participant(const ParsedScene& scene, const std::string& role) const {
  const Node root{scene.message, &scene.tree, "", {0, 0}};
  for (int i = 0; i < count(root, "participant"); ++i) {
    const Node p = child(root, "participant", i);
    if (has(p, "role") && text(p, "role") == role) return p;
  }
  throw UserError(file_ + ": the scene has no participant with role '" + role +
                  "' (participant { role: \"" + role + "\" ... })");
}

Node SceneReader::body(const ParsedScene& scene, const std::string& role,
                       const pb::FieldDescriptor* extension) const {
  FLEXDIE_ASSERT(extension && extension->is_extension() &&
                     extension->containing_type() == scene::Participant::descriptor(),
                 "not an extension of flexdie.scene.Participant");
  const Node p = participant(scene, role);
  const auto* r = p.message.GetReflection();
  if (!r->HasField(p.message, extension)) {
    std::string held;
    std::vector<const pb::FieldDescriptor*> fields;
    r->ListFields(p.message, &fields);
    for (const auto* f : fields)
      if (f->is_extension())
        held += std::string(held.empty() ? "" : ", ") + "[" + f->full_name() + "]";
    fail(p.location, "participant '" + role + "' has no body [" + extension->full_name() +
                         "] { ... }; write it in the participant's block" +
                         (held.empty() ? std::string() : " (it holds " + held + ")"));
  }
  const auto* tree = p.tree ? p.tree->GetTreeForNested(extension, -1) : nullptr;
  pb::TextFormat::ParseLocation at = p.location;
  if (p.tree) {
    const auto loc = p.tree->GetLocation(extension, -1);
    if (loc.line >= 0) at = loc;
  }
  return {r->GetMessage(p.message, extension), tree, role, at};
}

const pb::FieldDescriptor* extensionOf(const pb::Descriptor* body, const std::string& name) {
  const auto* extension = body->file()->FindExtensionByName(name);
  FLEXDIE_ASSERT(extension != nullptr, body->file()->name() + " declares no extension " + name);
  return extension;
}

}  // namespace flexdie::scene_reader
