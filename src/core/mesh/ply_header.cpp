#include "physics_mapper/core/mesh/internal/ply_header.h"

#include <algorithm>
#include <limits>
#include <sstream>

#include "physics_mapper/core/mesh/mesh_loader.h"
#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
constexpr std::uint64_t kUnknownType = 0;

/** @brief Bytes of a PLY scalar type in a binary file; kUnknownType for a name assimp does not know. */
std::uint64_t binaryBytes(const std::string& type)
{
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
    return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
    return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32")
    return 4;
  if (type == "double" || type == "float64" || type == "double64")
    return 8;
  return kUnknownType;
}

/** @brief The leading decimal digits of `text` (as assimp's strtoul10 reads a count), saturated. */
std::uint64_t leadingCount(const std::string& text)
{
  std::uint64_t value = 0;
  for (char c : text)
  {
    if (c < '0' || c > '9')
      break;
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10)
      return std::numeric_limits<std::uint64_t>::max();
    value = 10 * value + digit;
  }
  return value;
}

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b)
{
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

std::vector<std::string> tokens(const std::string& line)
{
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string token; in >> token;)
    out.push_back(token);
  return out;
}
}  // namespace

constexpr std::int64_t PlyHeader::kMaxElements;

PlyHeader PlyHeader::parse(const std::string& data)
{
  PlyHeader header;
  header.header_bytes_ = data.size();
  bool properties_open = false;
  std::size_t start = 0;
  while (start < data.size())
  {
    std::size_t end = data.find_first_of("\r\n", start);
    if (end == std::string::npos)
      end = data.size();
    const std::vector<std::string> words = tokens(data.substr(start, end - start));
    start = end + 1;
    if (!words.empty() && words[0] == "end_header")
    {
      if (data.compare(end, 2, "\r\n") == 0)
        ++start;
      header.header_bytes_ = std::min(start, data.size());
      break;
    }
    header.readLine(words, &properties_open);
  }
  return header;
}

void PlyHeader::readLine(const std::vector<std::string>& words, bool* properties_open)
{
  if (words.size() >= 2 && words[0] == "format")
  {
    format_ = words[1] == "ascii" ? Format::kAscii : Format::kBinary;
  }
  else if (words.size() >= 2 && words[0] == "element")
  {
    Element element;
    element.name = words[1];
    element.count = words.size() >= 3 ? leadingCount(words[2]) : 0;
    elements_.push_back(element);
    *properties_open = true;
  }
  else if (words.size() >= 3 && words[0] == "property" && *properties_open && !elements_.empty())
  {
    const bool list = words[1] == "list";
    const std::string& type = words[list ? 2 : 1];
    if (binaryBytes(type) == kUnknownType || (list && (words.size() < 4 || binaryBytes(words[3]) == kUnknownType)))
      *properties_open = false;  // assimp stops reading this element's properties here
    else
      elements_.back().min_bytes = saturatingAdd(elements_.back().min_bytes, valueBytes(type));
  }
}

std::uint64_t PlyHeader::valueBytes(const std::string& type) const
{
  switch (format_)
  {
    case Format::kAscii:
      return 2;  // a digit and a separator
    case Format::kBinary:
      return binaryBytes(type);
    default:
      return 1;
  }
}

void PlyHeader::check(std::size_t file_bytes, const std::string& name) const
{
  const std::uint64_t body = file_bytes > header_bytes_ ? file_bytes - header_bytes_ : 0;
  // The last ASCII value needs no separator after it.
  const std::uint64_t room = body + (format_ == Format::kAscii ? 1 : 0);
  std::uint64_t vertices = 0;
  std::uint64_t all = 0;
  std::uint64_t before = 0;  // the fewest bytes of the elements before this one
  for (const Element& element : elements_)
  {
    if (element.min_bytes > 0 && element.count > (room - std::min(room, before)) / element.min_bytes)
      throw MeshError("resource",
                      "'" + name + "' claims " + std::to_string(element.count) + " '" + element.name +
                          "' elements of at least " + std::to_string(element.min_bytes) + " bytes each" +
                          (before > 0 ? ", after " + std::to_string(before) + " bytes of elements before" : "") +
                          ", but has " + std::to_string(body) + " bytes after its header");
    before += element.count * element.min_bytes;  // within room: no overflow
    if (element.name == "vertex")
      vertices = saturatingAdd(vertices, element.count);
    all = saturatingAdd(all, element.count);
  }
  if (vertices > static_cast<std::uint64_t>(core::InputCheck::kMaxMeshVertices))
    throw MeshError("resource", "'" + name + "' has " + std::to_string(vertices) + " vertices, more than " +
                                    std::to_string(core::InputCheck::kMaxMeshVertices) + " (decimate it)");
  if (all > static_cast<std::uint64_t>(kMaxElements))
    throw MeshError("resource", "'" + name + "' has " + std::to_string(all) + " elements (vertices, faces, ...), " +
                                    "more than " + std::to_string(kMaxElements));
}

}  // namespace mesh
}  // namespace physics_mapper
