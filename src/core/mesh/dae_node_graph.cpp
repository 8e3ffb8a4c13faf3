#include "physics_mapper/core/mesh/internal/dae_node_graph.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "physics_mapper/core/mesh/mesh_loader.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
using Attributes = std::map<std::string, std::string>;

bool startsWith(const std::string& text, std::size_t at, const char* prefix)
{
  return text.compare(at, std::char_traits<char>::length(prefix), prefix) == 0;
}

bool isSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/** @brief The position after `end` searched from `from` (the text's end without one). */
std::size_t skipPast(const std::string& text, std::size_t from, const char* end)
{
  const std::size_t at = text.find(end, from);
  return at == std::string::npos ? text.size() : at + std::char_traits<char>::length(end);
}

/** @brief The position after a `<!DOCTYPE ...>` whose `<` is at `from` - 2 (internal subsets too). */
std::size_t skipDeclaration(const std::string& text, std::size_t from)
{
  int brackets = 0;
  char quote = 0;
  for (std::size_t at = from; at < text.size(); ++at)
  {
    const char c = text[at];
    if (quote != 0)
      quote = c == quote ? 0 : quote;
    else if (c == '"' || c == '\'')
      quote = c;
    else if (c == '[')
      ++brackets;
    else if (c == ']')
      --brackets;
    else if (c == '>' && brackets <= 0)
      return at + 1;
  }
  return text.size();
}

void appendUtf8(unsigned long code, std::string* out)
{
  if (code < 0x80)
  {
    out->push_back(static_cast<char>(code));
  }
  else if (code < 0x800)
  {
    out->push_back(static_cast<char>(0xc0 | (code >> 6)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  }
  else if (code < 0x10000)
  {
    out->push_back(static_cast<char>(0xe0 | (code >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  }
  else
  {
    out->push_back(static_cast<char>(0xf0 | ((code >> 18) & 0x07)));
    out->push_back(static_cast<char>(0x80 | ((code >> 12) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3f)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3f)));
  }
}

/** @brief An attribute value as pugixml gives it to assimp: entities decoded, \\t \\r \\n as spaces. */
std::string attributeValue(const std::string& raw)
{
  static const std::pair<const char*, char> kNamed[] = {
      {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&apos;", '\''}, {"&quot;", '"'}};
  std::string out;
  for (std::size_t at = 0; at < raw.size(); ++at)
  {
    const char c = raw[at];
    if (c == '\r' && at + 1 < raw.size() && raw[at + 1] == '\n')
      continue;  // one space for a CR LF pair
    if (isSpace(c))
    {
      out.push_back(' ');
      continue;
    }
    if (c != '&')
    {
      out.push_back(c);
      continue;
    }
    const std::size_t semicolon = raw.find(';', at);
    bool decoded = false;
    if (semicolon != std::string::npos && startsWith(raw, at, "&#"))
    {
      const bool hex = at + 2 < raw.size() && raw[at + 2] == 'x';
      const std::string digits = raw.substr(at + (hex ? 3 : 2), semicolon - at - (hex ? 3 : 2));
      char* end = nullptr;
      const unsigned long code = std::strtoul(digits.c_str(), &end, hex ? 16 : 10);
      decoded = !digits.empty() && end != nullptr && *end == '\0';
      if (decoded)
        appendUtf8(code, &out);
    }
    for (std::size_t k = 0; !decoded && k < sizeof(kNamed) / sizeof(kNamed[0]); ++k)
      if (startsWith(raw, at, kNamed[k].first))
      {
        out.push_back(kNamed[k].second);
        decoded = true;
      }
    if (decoded)
      at = semicolon;
    else
      out.push_back(c);
  }
  return out;
}

/**
 * @brief Reads the start tag whose name begins at `at`: its name, attributes and whether it
 * closes itself. @return the position after its `>`
 */
std::size_t readStartTag(const std::string& text, std::size_t at, std::string* name, Attributes* attributes,
                         bool* closed)
{
  const std::size_t end = text.find_first_of(" \t\r\n/>", at);
  *name = text.substr(at, (end == std::string::npos ? text.size() : end) - at);
  at = end == std::string::npos ? text.size() : end;
  *closed = false;
  while (at < text.size())
  {
    while (at < text.size() && isSpace(text[at]))
      ++at;
    if (at >= text.size() || text[at] == '>')
      return at + 1;
    if (text[at] == '/')
    {
      *closed = true;
      return skipPast(text, at, ">");
    }
    const std::size_t name_end = text.find_first_of(" \t\r\n=/>", at);
    const std::string key = text.substr(at, (name_end == std::string::npos ? text.size() : name_end) - at);
    at = text.find_first_not_of(" \t\r\n", name_end == std::string::npos ? text.size() : name_end);
    if (at == std::string::npos || text[at] != '=')
      continue;
    at = text.find_first_not_of(" \t\r\n", at + 1);
    if (at == std::string::npos || (text[at] != '"' && text[at] != '\''))
      continue;
    const std::size_t close = text.find(text[at], at + 1);
    const std::size_t value_end = close == std::string::npos ? text.size() : close;
    attributes->emplace(key, attributeValue(text.substr(at + 1, value_end - at - 1)));
    at = value_end + 1;
  }
  return text.size();
}

std::string attribute(const Attributes& attributes, const std::string& key, const std::string& otherwise = "")
{
  const auto found = attributes.find(key);
  return found == attributes.end() ? otherwise : found->second;
}

std::int64_t saturatingAdd(std::int64_t a, std::int64_t b)
{
  return a > std::numeric_limits<std::int64_t>::max() - b ? std::numeric_limits<std::int64_t>::max() : a + b;
}
}  // namespace

constexpr int DaeNodeGraph::kMaxDepth;
constexpr std::int64_t DaeNodeGraph::kMaxNodes;

DaeNodeGraph DaeNodeGraph::scan(const std::string& text)
{
  DaeNodeGraph graph;
  std::vector<std::pair<std::string, int>> open;  // open elements: name, node index or -1
  std::size_t at = text.find('<');
  while (at != std::string::npos && at < text.size())
  {
    if (startsWith(text, at, "<!--"))
      at = skipPast(text, at + 4, "-->");
    else if (startsWith(text, at, "<![CDATA["))
      at = skipPast(text, at + 9, "]]>");
    else if (startsWith(text, at, "<?"))
      at = skipPast(text, at + 2, "?>");
    else if (startsWith(text, at, "<!"))
      at = skipDeclaration(text, at + 2);
    else if (startsWith(text, at, "</"))
    {
      if (!open.empty())
        open.pop_back();
      at = skipPast(text, at + 2, ">");
    }
    else
    {
      std::string name;
      Attributes attributes;
      bool closed = false;
      at = readStartTag(text, at + 1, &name, &attributes, &closed);
      graph.startElement(name, attributes, &open);
      if (closed)
        open.pop_back();
    }
    at = text.find('<', at);
  }
  return graph;
}

void DaeNodeGraph::startElement(const std::string& element, const Attributes& attributes,
                                std::vector<std::pair<std::string, int>>* open)
{
  const std::string parent = open->empty() ? std::string() : open->back().first;
  const int parent_node = open->empty() ? -1 : open->back().second;
  const bool top = open->size() >= 2 && (*open)[open->size() - 2].first == "COLLADA";
  int index = -1;
  const bool scene = element == "visual_scene" && parent == "library_visual_scenes" && top;
  const bool library_top = element == "node" && parent == "library_nodes" && top;
  if (scene || library_top || (element == "node" && parent_node >= 0))
  {
    index = static_cast<int>(nodes_.size());
    Node node;
    node.id = attribute(attributes, "id");
    node.name = attribute(attributes, "name", scene ? "Scene" : "");
    if (parent_node >= 0)
    {
      node.depth = nodes_[parent_node].depth + 1;
      nodes_[parent_node].children.push_back(index);
    }
    else
    {
      library_[node.id] = index;
    }
    nodes_.push_back(node);
  }
  else if (element == "instance_node" && parent_node >= 0)
  {
    const std::string url = attribute(attributes, "url");
    if (!url.empty() && url[0] == '#')
      nodes_[parent_node].instances.push_back(url.substr(1));
  }
  else if (element == "instance_visual_scene" && parent == "scene" && top && !has_root_)
  {
    const std::string url = attribute(attributes, "url");
    has_root_ = !url.empty() && url[0] == '#';
    if (has_root_)
      root_url_ = url.substr(1);
  }
  open->emplace_back(element, index);
}

int DaeNodeGraph::nestingDepth() const
{
  int depth = 0;
  for (const Node& node : nodes_)
    depth = std::max(depth, node.depth);
  return depth;
}

std::map<std::string, int> DaeNodeGraph::sceneNames(int root) const
{
  // Pre-order over the nesting, as assimp's FindNode: the first node with the name or id wins.
  std::map<std::string, int> names;
  std::vector<int> pending = {root};
  while (!pending.empty())
  {
    const int n = pending.back();
    pending.pop_back();
    names.emplace(nodes_[n].name, n);
    names.emplace(nodes_[n].id, n);
    pending.insert(pending.end(), nodes_[n].children.rbegin(), nodes_[n].children.rend());
  }
  return names;
}

DaeNodeGraph::Expansion DaeNodeGraph::expand() const
{
  Expansion result;
  const auto root = has_root_ ? library_.find(root_url_) : library_.end();
  if (root == library_.end())
    return result;  // assimp builds no scene
  const std::map<std::string, int> scene = sceneNames(root->second);
  enum Colour : char
  {
    kNew,
    kOpen,
    kDone
  };
  std::vector<Colour> colour(nodes_.size(), kNew);
  std::vector<std::int64_t> count(nodes_.size(), 1);
  std::vector<int> depth(nodes_.size(), 1);
  std::vector<std::vector<int>> edges(nodes_.size());
  std::vector<std::pair<int, std::size_t>> path = {{root->second, 0}};
  colour[root->second] = kOpen;
  while (!path.empty())
  {
    const int n = path.back().first;
    if (path.back().second == 0)
      edges[n] = targets(n, scene, &count[n]);
    if (path.back().second < edges[n].size())
    {
      const int next = edges[n][path.back().second++];
      if (colour[next] == kOpen)
      {
        auto on = std::find_if(path.begin(), path.end(),
                               [next](const std::pair<int, std::size_t>& entry) { return entry.first == next; });
        for (; on != path.end(); ++on)
          result.cycle.push_back(on->first);
        result.cycle.push_back(next);
        return result;
      }
      if (colour[next] == kNew)
      {
        colour[next] = kOpen;
        path.emplace_back(next, 0);
      }
      continue;
    }
    for (int m : edges[n])
    {
      count[n] = saturatingAdd(count[n], count[m]);
      depth[n] = std::max(depth[n], depth[m] + 1);
    }
    colour[n] = kDone;
    path.pop_back();
  }
  result.nodes = count[root->second];
  result.depth = depth[root->second];
  return result;
}

std::vector<int> DaeNodeGraph::targets(int n, const std::map<std::string, int>& scene, std::int64_t* unresolved) const
{
  // assimp's ResolveNodeInstances: the library by id, then the scene by name or id. A reference
  // to nothing costs assimp a search of the scene: it counts as a node.
  std::vector<int> out = nodes_[n].children;
  for (const std::string& target : nodes_[n].instances)
  {
    const auto in_library = library_.find(target);
    const auto in_scene = scene.find(target);
    if (in_library != library_.end())
      out.push_back(in_library->second);
    else if (in_scene != scene.end())
      out.push_back(in_scene->second);
    else
      *unresolved = saturatingAdd(*unresolved, 1);
  }
  return out;
}

std::string DaeNodeGraph::label(int n) const
{
  if (!nodes_[n].id.empty())
    return "'" + nodes_[n].id + "'";
  if (!nodes_[n].name.empty())
    return "(named '" + nodes_[n].name + "')";
  return "(node " + std::to_string(n) + ", no id)";
}

std::int64_t DaeNodeGraph::expandedNodes() const
{
  return expand().nodes;
}

void DaeNodeGraph::check(const std::string& name) const
{
  const int nesting = nestingDepth();
  if (nesting > kMaxDepth)
    throw MeshError("resource", "'" + name + "' has node elements nested " + std::to_string(nesting) +
                                    " levels deep, more than " + std::to_string(kMaxDepth));
  const Expansion expansion = expand();
  if (!expansion.cycle.empty())
  {
    std::string cycle;
    for (int n : expansion.cycle)
      cycle += (cycle.empty() ? "" : " -> ") + label(n);
    throw MeshError("resource", "'" + name + "' has a cycle of instance_node references: " + cycle);
  }
  if (expansion.depth > kMaxDepth)
    throw MeshError("resource", "'" + name + "' has a scene " + std::to_string(expansion.depth) +
                                    " levels deep once instance_node references are expanded, more than " +
                                    std::to_string(kMaxDepth));
  if (expansion.nodes > kMaxNodes)
    throw MeshError("resource", "'" + name + "' has " + std::to_string(expansion.nodes) +
                                    " scene nodes once instance_node references are expanded, more than " +
                                    std::to_string(kMaxNodes));
}

}  // namespace mesh
}  // namespace physics_mapper
