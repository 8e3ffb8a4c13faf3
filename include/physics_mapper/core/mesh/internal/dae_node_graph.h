/**
 * @file dae_node_graph.h
 * @brief The node graph of a COLLADA file (nesting and instance_node), read without assimp.
 *
 * Internal to the mesh library (MeshFileCheck calls it).
 */
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace mesh
{
/**
 * @brief The `<node>` elements of a DAE and their edges as assimp's COLLADA loader builds its
 * scene: the nodes nested in each other, in a `<visual_scene>` or at the top of
 * `<library_nodes>`, and each `<instance_node url="#x">`, which assimp copies in as a child
 * (x is looked up among the visual scenes and the library's top nodes by id, then in the
 * scene by name or id).
 *
 * assimp recurses over the nesting and over the copies: a cycle or a deep chain overflows the
 * stack, and a chain of n nodes that each instance the next twice makes 2^n nodes
 * (docs/design.md, Meshes). check() refuses these from the text.
 */
class DaeNodeGraph
{
 public:
  /** Levels of the scene once instance_node is expanded, and of any nesting in the file. */
  static constexpr int kMaxDepth = 256;
  /** Nodes of the scene once instance_node is expanded. */
  static constexpr std::int64_t kMaxNodes = 10000;

  /** @brief Reads the node elements of a COLLADA document (other elements are skipped). */
  static DaeNodeGraph scan(const std::string& text);

  /**
   * @brief Throws MeshError("resource") for a cycle of instance_node references, nodes nested
   * or expanded more than kMaxDepth levels deep, or a scene of more than kMaxNodes nodes.
   */
  void check(const std::string& name) const;

  /** @brief The deepest nesting of node elements in the file (a visual scene is level 1). */
  int nestingDepth() const;
  /** @brief Nodes of the expanded scene, including its visual scene (saturates above kMaxNodes). */
  std::int64_t expandedNodes() const;

 private:
  struct Node
  {
    std::string id;
    std::string name;
    int depth = 1;
    std::vector<int> children;
    std::vector<std::string> instances;  ///< instance_node urls without their '#'
  };
  struct Expansion
  {
    std::int64_t nodes = 0;
    int depth = 0;
    std::vector<int> cycle;  ///< nodes of a cycle, empty without one
  };

  void startElement(const std::string& element, const std::map<std::string, std::string>& attributes,
                    std::vector<std::pair<std::string, int>>* open);
  std::map<std::string, int> sceneNames(int root) const;
  std::vector<int> targets(int node, const std::map<std::string, int>& scene, std::int64_t* unresolved) const;
  Expansion expand() const;
  std::string label(int node) const;

  std::vector<Node> nodes_;
  std::map<std::string, int> library_;  ///< visual scenes and library top nodes by id (last wins)
  std::string root_url_;                ///< the <scene>'s instance_visual_scene, without '#'
  bool has_root_ = false;
};

}  // namespace mesh
}  // namespace physics_mapper
