#include "protocol/SpringChainBlock.hpp"

#include "protocol/SceneReader.hpp"
#include "spring_chain.pb.h"

namespace flexdie {
namespace {

using namespace scene_reader;

SpringChainParameters readSpringChain(const SceneReader& in, const Node& node) {
  SpringChainParameters c;  // defaults live in the struct (base/SpringChainParameters.hpp)
  c.role = node.path;
  c.nodes = in.integer(node, "nodes", {3, 10000}, c.nodes);
  c.x0 = in.number(node, "x0", kAny, c.x0);
  c.spacing = in.number(node, "spacing", kAny, c.spacing);
  if (c.spacing == 0) in.fail(in.where(node, "spacing"), node.path + ".spacing must not be 0");
  c.stiffness = in.number(node, "stiffness", kPositive, c.stiffness);
  c.cubic = in.number(node, "cubic", {0, kInf}, c.cubic);
  c.interface_nodes =
      in.integer(node, "interface_nodes", {1, double(c.nodes - 1)}, c.interface_nodes);
  c.driven = in.flag(node, "driven", c.driven);
  c.elongation_increment_limit =
      in.number(node, "elongation_increment_limit", kPositive, c.elongation_increment_limit);
  return c;
}

}  // namespace

SpringChainParameters readSpringChainBlock(const ParsedScene& scene, const std::string& role) {
  const SceneReader in(scene.file);
  return readSpringChain(
      in, in.body(scene, role, extensionOf(stand_in::SpringChain::descriptor(), "spring_chain")));
}

SpringChainParameters readSpringChainBlock(const std::string& scene_file, const std::string& role) {
  return readSpringChainBlock(*readSceneFile(scene_file), role);
}

SpringChainParameters parseSpringChainBlock(const std::string& text, const std::string& source_name,
                                            const std::string& role) {
  return readSpringChainBlock(*parseSceneText(text, source_name), role);
}

}  // namespace flexdie
