// The reading of a scene file (protobuf text format, schema proto/scene.proto), shared by the
// coupler's scene loader (protocol/SceneLoader.cpp) and the readers of the participants' bodies
// (protocol/SheetBlock.cpp, DieBlock.cpp, SpringChainBlock.cpp; a new body type's reader uses it
// the same way). The text is parsed strictly, except that a participant's body of a type the
// program does not link (an extension of flexdie.scene.Participant it has no descriptor for) is
// skipped; a body it links is parsed strictly. Typed access with defaults and ranges; every
// error is a UserError that names the file, line and column, and the field's path, e.g.
//   cases/x.textproto:12:5: sheet.material.poisson_ratio = 0.7 lies outside (-1, 0.5)
// where a body's path starts with its participant's role.
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "scene.pb.h"

namespace flexdie::scene_reader {

namespace pb = google::protobuf;

// A closed or open interval of accepted values.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const;  // e.g. "(0, inf)", "[1, 6]"
};
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline const Range kPositive{0, kInf, true, true};
inline const Range kAny{-kInf, kInf};

// A message of the scene with where it stands in the file.
struct Node {
  const pb::Message& message;
  const pb::TextFormat::ParseInfoTree* tree;  // null for absent messages
  std::string path;                           // e.g. "sheet.material"
  pb::TextFormat::ParseLocation location;     // where the message starts
};

// A parsed scene file.
struct ParsedScene {
  std::string file;  // the name errors give
  scene::Scene message;
  pb::TextFormat::ParseInfoTree tree;
};

// Which participants' bodies parseSceneText parses: each whose type the program links (the
// bodies' readers, a branch's comparison), or none, all skipped as unknown (the coupler's part:
// each participant reads its own body, whatever the program links).
enum class Bodies { Linked, None };

// The scene in `text`; a UserError "source_name:line:column: ..." at the first syntax error, a
// field the schema lacks or a value of the wrong type.
std::unique_ptr<ParsedScene> parseSceneText(const std::string& text, const std::string& source_name,
                                            Bodies bodies = Bodies::Linked);
// The same for a file; a UserError naming it when it cannot be read.
std::unique_ptr<ParsedScene> readSceneFile(const std::string& path);

class SceneReader {
 public:
  explicit SceneReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const pb::TextFormat::ParseLocation& at, const std::string& what) const;

  const pb::FieldDescriptor* field(const Node& node, const char* name) const;
  bool has(const Node& node, const char* name) const;
  pb::TextFormat::ParseLocation where(const Node& node, const char* name, int index = -1) const;
  std::string path(const Node& node, const char* name) const;

  Node child(const Node& node, const char* name, int index = -1) const;
  Node required(const Node& node, const char* name) const;  // "missing block path { ... }"
  int count(const Node& node, const char* name) const;

  // A number in range; absent: fallback, or "missing field path" without one.
  double number(const Node& node, const char* name, const Range& range,
                std::optional<double> fallback = std::nullopt) const;
  int integer(const Node& node, const char* name, const Range& range,
              std::optional<double> fallback = std::nullopt) const;
  bool flag(const Node& node, const char* name, bool fallback) const;
  std::string text(const Node& node, const char* name,
                   std::optional<std::string> fallback = std::nullopt) const;
  // Enum value; value 0 (`*_UNSPECIFIED`, or the first value) counts as absent.
  int enumeration(const Node& node, const char* name, std::optional<int> fallback) const;

  // The scene's participant block with this role; a UserError naming the role and the file
  // when there is none.
  Node participant(const ParsedScene& scene, const std::string& role) const;
  // The body of that participant, the extension `extension` of flexdie.scene.Participant (e.g.
  // flexdie.sheet.sheet), as a node whose path is the role; a UserError naming the role, the
  // block to write (`[flexdie.sheet.sheet] { ... }`) and file:line:column when it is absent.
  Node body(const ParsedScene& scene, const std::string& role,
            const pb::FieldDescriptor* extension) const;

 private:
  std::string file_;
};

// The descriptor of the extension `name` declared in the file of `body` (e.g. Sheet and
// "sheet"), for SceneReader::body.
const pb::FieldDescriptor* extensionOf(const pb::Descriptor* body, const std::string& name);

}  // namespace flexdie::scene_reader
